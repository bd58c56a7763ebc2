// Decode and encode speed of the generated C++ codec, each beside a floor
// measured in the same run: copying the packet's bytes and computing their
// CRC-16 with the runtime's own CRC (what any decoder must at least do).
//
// imc-bench [seconds per figure]
//
// Times are this thread's CPU time (CLOCK_THREAD_CPUTIME_ID), so that other
// work on a shared machine does not count; wall time would. The figures of a
// message are measured interleaved: rounds of one short batch of each (floor,
// decode, ...), so that the machine's speed, which drifts, is the same for
// the floor and for what is compared with it. A figure is the median over the
// rounds, and a ratio the median of the rounds' own ratios, given with the
// spread of the middle half of them. Two rows decode and encode the packet in
// the byte order that is not the host's, which goes through one routine for
// every type. For TrexPlan, two last rows, for scale: a decoder written by
// hand for that one message (by_hand below), the making and freeing of a
// new message's objects alone, with no decoding (objects_alone), and the
// borrowing view (imc/views.hpp): parse alone, parse and walk every field,
// parse and to_owned(), and imc::view::walk (the one-pass walk that checks
// each field as it visits it, the same sum as the walk after parse); and the
// lengths' chain alone (by_hand::lengths), the
// one sequence of dependent loads every decoder of that packet follows, set
// beside the goals in nanoseconds, and that chain with each load
// bounds-checked (by_hand::lengths_checked), as a safe walk must. The last
// row of each message is the floor the goals
// of issue 32 were set with: the same copy, and the CRC by the table method
// (the one before carry-less multiplication, still the fallback); each goal
// is printed against both floors.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "imc/imc.hpp"
#include "imc/json.hpp"
#include "imc/views.hpp"

#if IMC_BENCH_DUNE
#include <DUNE/IMC/Definitions.hpp>
#include <DUNE/IMC/Packet.hpp>
#endif

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

volatile std::uint32_t sink;  // keeps results alive

/// How many calls of f take about `seconds` (after a warm-up).
template <class F>
std::size_t calls_for(double seconds, F& f) {
  for (int i = 0; i < 1000; ++i)
    f();
  std::size_t calls = 1000;
  for (;;) {
    const double start = cpu_seconds();
    for (std::size_t i = 0; i < calls; ++i)
      f();
    const double spent = cpu_seconds() - start;
    if (spent >= seconds / 4)
      return std::max<std::size_t>(
          1, static_cast<std::size_t>(static_cast<double>(calls) * seconds / spent));
    calls *= 2;
  }
}

/// Nanoseconds per call of f over one batch of `calls`.
template <class F>
double batch_ns(F& f, std::size_t calls) {
  const double start = cpu_seconds();
  for (std::size_t i = 0; i < calls; ++i)
    f();
  return (cpu_seconds() - start) * 1e9 / static_cast<double>(calls);
}

/// The value at fraction q (0 to 1) of the sorted values.
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

/// One figure: nanoseconds per call in each round.
struct Series {
  const char* what;
  std::vector<double> ns;
};

/// The goal of a row (issue 32), printed beside it: at most `ratio` times the
/// time of row `of` of the same table (0: the floor), or none (ratio 0).
struct Goal {
  double ratio = 0;
  std::size_t of = 0;
};

/// Runs the figures interleaved for about `seconds` each; the first is the floor.
template <class... F>
std::vector<Series> interleaved(double seconds, std::vector<const char*> names, F&... fs) {
  constexpr double batch = 0.02;  // seconds per batch
  const int rounds = std::max(5, static_cast<int>(seconds / batch));
  const std::size_t calls[] = {calls_for(batch, fs)...};
  std::vector<Series> out;
  for (const char* name : names)
    out.push_back({name, {}});
  for (int r = 0; r < rounds; ++r) {
    std::size_t i = 0;
    ((out[i].ns.push_back(batch_ns(fs, calls[i])), ++i), ...);
  }
  return out;
}

/// A message of the bench's cases (benches/cases/NAME.json, canonical JSON
/// shared with the Rust and Python benches, so that their figures compare).
template <class M>
M load_case(const char* name) {
  const std::string path = std::string(IMC_BENCH_CASES) + "/" + name + ".json";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  auto message = imc::json::from_json(text.str());
  if (!in || !message.ok()) {
    std::fprintf(stderr, "imc-bench: cannot read %s\n", path.c_str());
    std::exit(1);
  }
  const M* typed = dynamic_cast<const M*>(message->get());
  if (typed == nullptr) {
    std::fprintf(stderr, "imc-bench: %s is not a %s\n", path.c_str(), M::ABBREV.data());
    std::exit(1);
  }
  return *typed;
}

/// For scale, not a codec: TrexPlan decoded into a reused message by a
/// decoder written by hand for that one message, the cheapest shape we know:
/// the CRC, then one function with every field in line, strings of the same
/// size copied in place without a call. It reads little-endian packets only, has no depth
/// limit and no error detail, all of which the generated decoder must have.
namespace by_hand {

struct Cursor {
  const std::uint8_t* p;
  const std::uint8_t* end;
};

IMC_ALWAYS_INLINE bool u16(Cursor& c, std::uint16_t& v) {
  if (c.end - c.p < 2) return false;
  std::memcpy(&v, c.p, 2);
  c.p += 2;
  return true;
}

IMC_ALWAYS_INLINE bool text(Cursor& c, std::string& s) {
  std::uint16_t n = 0;
  if (!u16(c, n) || static_cast<std::size_t>(c.end - c.p) < n) return false;
  if (s.size() == n && n <= 16)  // the bound drops copy_short's memcpy branch (2.7x -> 2.4x)
    imc::detail::copy_short(reinterpret_cast<std::uint8_t*>(&s[0]), c.p, n);
  else
    s.assign(reinterpret_cast<const char*>(c.p), n);
  c.p += n;
  return true;
}

bool decode(const std::vector<std::uint8_t>& packet, imc::TrexPlan& m) {
  const std::uint8_t* b = packet.data();
  std::uint16_t sync = 0;
  std::uint16_t id = 0;
  std::uint16_t size = 0;
  std::uint16_t crc = 0;
  if (packet.size() < 22) return false;
  std::memcpy(&sync, b, 2);
  std::memcpy(&id, b + 2, 2);
  std::memcpy(&size, b + 4, 2);
  if (sync != 0xFE54 || id != imc::TrexPlan::ID || packet.size() < 22u + size) return false;
  std::memcpy(&crc, b + 20 + size, 2);
  if (imc::crc16(b, 20u + size) != crc) return false;
  std::memcpy(&m.header.timestamp, b + 6, 8);
  std::memcpy(&m.header.src, b + 14, 2);
  m.header.src_ent = b[16];
  std::memcpy(&m.header.dst, b + 17, 2);
  m.header.dst_ent = b[19];
  Cursor c{b + 20, b + 20 + size};
  std::uint16_t tokens = 0;
  if (!text(c, m.reactor) || !u16(c, tokens)) return false;
  m.tokens.resize(tokens);
  for (auto& t : m.tokens) {
    std::uint16_t attributes = 0;
    if (!u16(c, id) || id != imc::TrexToken::ID) return false;
    imc::TrexToken& token = t ? *t : t.emplace();
    if (!text(c, token.timeline) || !text(c, token.predicate) || !u16(c, attributes)) return false;
    token.attributes.resize(attributes);
    for (auto& a : token.attributes) {
      if (!u16(c, id) || id != imc::TrexAttribute::ID) return false;
      imc::TrexAttribute& attribute = a ? *a : a.emplace();
      if (!text(c, attribute.name) || c.p == c.end) return false;
      attribute.attr_type = static_cast<imc::TrexAttribute::AttrType>(*c.p++);
      if (!text(c, attribute.min) || !text(c, attribute.max)) return false;
    }
  }
  return c.p == c.end;
}

/// The one chain every decoder of this packet follows, and no more: each
/// string's length says where the next field starts, so the walk is a
/// sequence of loads, each waiting for the one before. No check, no copy, no
/// message: a lower bound of any decoder (and view walk) of TrexPlan that
/// reads its lengths in order, set beside the goals by report_chain.
std::uint32_t lengths(const std::vector<std::uint8_t>& packet) {
  const std::uint8_t* p = packet.data() + imc::header_size;
  const auto next = [&p] {
    std::uint16_t n = 0;
    std::memcpy(&n, p, 2);
    return n;
  };
  std::uint32_t sum = 0;
  p += 2 + next();  // reactor
  const std::uint16_t tokens = next();
  p += 2;
  for (std::uint16_t t = 0; t < tokens; ++t) {
    p += 2;           // the token's id
    p += 2 + next();  // timeline
    p += 2 + next();  // predicate
    const std::uint16_t attributes = next();
    p += 2;
    for (std::uint16_t a = 0; a < attributes; ++a) {
      p += 2;           // the attribute's id
      p += 2 + next();  // name
      sum += *p++;      // attr_type
      p += 2 + next();  // min
      p += 2 + next();  // max
    }
  }
  return sum + static_cast<std::uint32_t>(p - packet.data());
}

/// The same chain with a bounds check before each load, as a safe walk must
/// make them (and as the Rust bench's `lengths` does, by its slice indexing):
/// each check beside the load it guards, off the chain; 0 when cut short.
std::uint32_t lengths_checked(const std::vector<std::uint8_t>& packet) {
  const std::uint8_t* p = packet.data() + imc::header_size;
  const auto end = reinterpret_cast<std::uintptr_t>(packet.data() + packet.size() - 2);
  const auto has = [end](const std::uint8_t* q, std::size_t n) {
    return reinterpret_cast<std::uintptr_t>(q) + n <= end;
  };
  // the 2-byte prefix at p, if there (else `ok` false)
  bool ok = true;
  const auto next = [&p, &has, &ok] {
    std::uint16_t n = 0;
    if (has(p, 2)) {
      std::memcpy(&n, p, 2);
    } else {
      ok = false;
    }
    return n;
  };
  // a string: its length, then past it, if it is all there
  const auto skip = [&p, &has, &ok, &next] {
    const std::size_t n = next();
    if (!ok || !has(p, 2 + n)) return false;
    p += 2 + n;
    return true;
  };
  std::uint32_t sum = 0;
  if (!skip()) return 0;  // reactor
  std::uint16_t tokens = next();
  if (!ok) return 0;
  p += 2;
  for (; tokens != 0; --tokens) {
    p += 2;                            // the token's id
    if (!skip() || !skip()) return 0;  // timeline, predicate
    std::uint16_t attributes = next();
    if (!ok) return 0;
    p += 2;
    for (; attributes != 0; --attributes) {
      p += 2;                               // the attribute's id
      if (!skip() || !has(p, 1)) return 0;  // name
      sum += *p++;                          // attr_type
      if (!skip() || !skip()) return 0;     // min, max
    }
  }
  return sum + static_cast<std::uint32_t>(p - packet.data());
}

}  // namespace by_hand

/// For scale, not a codec: what decoding into a new TrexPlan must do besides
/// decoding. It makes the message, its nested messages and its vectors, in the
/// shape of `shape` but with every string empty, and frees them: as `new`, the
/// handles' `emplace` and the vectors' `resize` do, so through the runtime's
/// message cache.
std::uint32_t objects_alone(const imc::TrexPlan& shape) {
  std::unique_ptr<imc::TrexPlan> m(new imc::TrexPlan);
  m->tokens.resize(shape.tokens.size());
  for (std::size_t i = 0; i < shape.tokens.size(); ++i) {
    if (!shape.tokens[i]) continue;
    const auto& attributes = shape.tokens[i]->attributes;
    imc::TrexToken& token = m->tokens[i].emplace();
    token.attributes.resize(attributes.size());
    for (std::size_t j = 0; j < attributes.size(); ++j)
      if (attributes[j]) token.attributes[j].emplace();
  }
  return static_cast<std::uint32_t>(m->tokens.size());
}

/// The floor: copy the packet's bytes into `copy` and CRC-16 them, what any
/// decoder must at least do.
auto floor_of(const std::vector<std::uint8_t>& packet, std::vector<std::uint8_t>& copy) {
  return [&packet, &copy] {
    std::memcpy(copy.data(), packet.data(), packet.size());
    sink = imc::crc16(copy.data(), copy.size() - 2);
  };
}

/// The floor the goals of issue 32 were set with: the same copy, and the CRC-16
/// by the table method (before the carry-less multiplication made it 4x faster).
auto table_floor_of(const std::vector<std::uint8_t>& packet, std::vector<std::uint8_t>& copy) {
  return [&packet, &copy] {
    std::memcpy(copy.data(), packet.data(), packet.size());
    sink = imc::detail::crc16_by(imc::detail::Crc16Method::table, copy.data(), copy.size() - 2);
  };
}

/// Every field of a TrexPlan read through its view, as a user walks it: each
/// number, and each string's length and first byte.
std::uint32_t walk(const imc::view::Packet& packet) {
  const auto text = [](std::string_view s) {
    return static_cast<std::uint32_t>(s.size() +
                                      (s.empty() ? 0 : static_cast<unsigned char>(s[0])));
  };
  const auto plan = packet.as<imc::views::TrexPlan>();
  std::uint32_t sum = text(plan.reactor());
  for (const auto token : plan.tokens()) {
    if (!token) continue;
    sum += text(token.timeline()) + text(token.predicate());
    for (const auto a : token.attributes()) {
      if (!a) continue;
      sum += text(a.name()) + static_cast<std::uint32_t>(a.attr_type()) + text(a.min()) +
             text(a.max());
    }
  }
  return sum;
}

/// The same sum by imc::view::walk, which checks the packet as it visits it
/// (one pass, no parse first); 0 when the packet does not check.
std::uint32_t walk_in_one_pass(const std::vector<std::uint8_t>& packet) {
  std::uint32_t sum = 0;
  const auto visit = [&sum](const char*, auto value) {
    using T = decltype(value);
    if constexpr (std::is_same_v<T, std::string_view>) {
      sum += static_cast<std::uint32_t>(value.size() +
                                        (value.empty() ? 0 : static_cast<unsigned char>(value[0])));
    } else if constexpr (std::is_enum_v<T>) {
      sum += static_cast<std::uint32_t>(value);
    }
  };
  return imc::view::walk(packet, visit).ok() ? sum : 0;
}

/// The same sum from the owning message, to check the walk.
std::uint32_t walk_owned(const imc::TrexPlan& plan) {
  const auto text = [](const std::string& s) {
    return static_cast<std::uint32_t>(s.size() +
                                      (s.empty() ? 0 : static_cast<unsigned char>(s[0])));
  };
  std::uint32_t sum = text(plan.reactor);
  for (const auto& token : plan.tokens) {
    if (!token) continue;
    sum += text(token->timeline) + text(token->predicate);
    for (const auto& a : token->attributes) {
      if (!a) continue;
      sum += text(a->name) + static_cast<std::uint32_t>(a->attr_type) + text(a->min) + text(a->max);
    }
  }
  return sum;
}

/// The sum of the attributes' attr_type, to check by_hand::lengths's walk.
std::uint32_t attr_sum(const imc::TrexPlan& plan) {
  std::uint32_t sum = 0;
  for (const auto& token : plan.tokens)
    if (token)
      for (const auto& a : token->attributes)
        if (a) sum += static_cast<std::uint32_t>(a->attr_type);
  return sum;
}

/// The row of by_hand::lengths, which report_chain finds by its name.
constexpr const char* lengths_row = "lengths alone (no check, no copy)";

/// Our decoder into a new message, which it frees.
auto decode_new_of(const std::vector<std::uint8_t>& packet) {
  return [&packet] {
    auto m = imc::decode(packet);
    sink = m.ok() ? (*m)->message_id() : 0;
  };
}

/// The goals of measure's rows: decode into a new message, into a reused one,
/// encode (x floor), the other byte order's decode and encode (x this order's);
/// for TrexPlan's view, parse and walk every field (1.3x floor) and parse and
/// to_owned() (a new message: 2x).
template <class M>
std::vector<Goal> goals_of() {
  if constexpr (std::is_same_v<M, imc::TrexPlan>)
    return {{}, {2.0, 0}, {1.5, 0}, {2.0, 0}, {2.0, 2}, {2.0, 3},
            {}, {},       {},       {1.3, 0}, {2.0, 0}, {1.3, 0}};
  else
    return {{}, {1.3, 0}, {}, {}, {1.3, 2}, {1.3, 3}};
}

template <class M>
std::vector<Series> measure(const M& message, double seconds, std::size_t& size) {
  std::vector<std::uint8_t> packet = *imc::encode(message);
  size = packet.size();
  std::vector<std::uint8_t> copy(packet.size());
  auto floor = floor_of(packet, copy);
  auto decode = decode_new_of(packet);
  M into;
  auto decode_reused = [&] { sink = static_cast<std::uint32_t>(imc::decode(packet, into).code); };
  std::vector<std::uint8_t> out;
  auto encode = [&] { sink = static_cast<std::uint32_t>(imc::encode(message, out).code); };
  // The byte order that is not the host's: each message's codec compiled a
  // second time with Swap (imc/codec.hpp).
  const imc::ByteOrder other = imc::host_byte_order() == imc::ByteOrder::little
                                   ? imc::ByteOrder::big
                                   : imc::ByteOrder::little;
  const std::vector<std::uint8_t> swapped = *imc::encode(message, other);
  M into_swapped;
  auto decode_swapped = [&] {
    sink = static_cast<std::uint32_t>(imc::decode(swapped, into_swapped).code);
  };
  auto encode_swapped = [&] {
    sink = static_cast<std::uint32_t>(imc::encode(message, out, other).code);
  };
  std::vector<const char*> names = {"floor (copy + CRC-16)",
                                    "decode",
                                    "decode (reused msg)",
                                    "encode",
                                    "other byte order: decode (reused)",
                                    "other byte order: encode"};
  std::vector<Series> series;
  M by_hand_into;
  auto table_floor = table_floor_of(packet, copy);
  bool views_agree = true;
  if constexpr (std::is_same_v<M, imc::TrexPlan>) {
    auto decode_by_hand = [&] { sink = by_hand::decode(packet, by_hand_into); };
    auto lengths_alone = [&] { sink = by_hand::lengths(packet); };
    auto lengths_checked = [&] { sink = by_hand::lengths_checked(packet); };
    auto make_objects = [&] { sink = objects_alone(message); };
    auto view_parse = [&] {
      auto v = imc::view::parse(packet);
      sink = v.ok() ? v->message.id() : 0;
    };
    auto view_walk = [&] {
      auto v = imc::view::parse(packet);
      sink = v.ok() ? walk(*v) : 0;
    };
    auto view_owned = [&] {
      auto v = imc::view::parse(packet);
      sink = v.ok() ? v->to_owned()->message_id() : 0;
    };
    auto view_walk_one_pass = [&] { sink = walk_in_one_pass(packet); };
    names.push_back("by hand, for scale");
    names.push_back("new msg's objects alone, no decode");
    names.push_back("view: parse (checks) alone");
    names.push_back("view: parse + walk every field");
    names.push_back("view: parse + to_owned (new msg)");
    names.push_back("view: walk in one pass (checks as it goes)");
    names.push_back(lengths_row);
    names.push_back("lengths, each load bounds-checked");
    names.push_back("floor, table CRC (the goals')");
    series =
        interleaved(seconds, names, floor, decode, decode_reused, encode, decode_swapped,
                    encode_swapped, decode_by_hand, make_objects, view_parse, view_walk, view_owned,
                    view_walk_one_pass, lengths_alone, lengths_checked, table_floor);
    auto v = imc::view::parse(packet);
    views_agree = v.ok() && *v->to_owned() == message && walk(*v) == walk_owned(message) &&
                  walk_in_one_pass(packet) == walk_owned(message) &&
                  by_hand::lengths(packet) ==
                      packet.size() - imc::footer_size + std::size_t{attr_sum(message)} &&
                  by_hand::lengths_checked(packet) == by_hand::lengths(packet);
  } else {
    by_hand_into = message;
    names.push_back("floor, table CRC (the goals')");
    series = interleaved(seconds, names, floor, decode, decode_reused, encode, decode_swapped,
                         encode_swapped, table_floor);
  }
  if (!(into == message) || !(into_swapped == message) || !(by_hand_into == message) ||
      !views_agree) {
    std::fprintf(stderr, "imc-bench: %s does not round-trip\n", M::ABBREV.data());
    std::exit(1);
  }
  return series;
}

#if IMC_BENCH_DUNE
/// Our codec beside DUNE's (its IMC code as the imcpy sdist ships it, built
/// by benches/cpp/run --dune), on the same packet, interleaved in the same
/// rounds: the floor, then each of ours followed by DUNE's doing the same.
/// DUNE's decoder must give back a message that it encodes to the same bytes.
std::vector<Series> beside_dune(const std::vector<std::uint8_t>& packet, double seconds) {
  const auto n = static_cast<std::uint16_t>(packet.size());
  std::unique_ptr<DUNE::IMC::Message> dune_into(DUNE::IMC::Packet::deserialize(packet.data(), n));
  std::vector<std::uint8_t> dune_out(imc::max_packet_size);
  auto dune_serialize = [&] {
    return DUNE::IMC::Packet::serialize(dune_into.get(), dune_out.data(),
                                        static_cast<std::uint16_t>(dune_out.size()));
  };
  if (dune_serialize() != n || std::memcmp(dune_out.data(), packet.data(), n) != 0) {
    std::fprintf(stderr, "imc-bench: DUNE does not encode its decoded %s to the same bytes\n",
                 dune_into->getName());
    std::exit(1);
  }
  std::vector<std::uint8_t> copy(packet.size());
  auto floor = floor_of(packet, copy);
  auto ours_new = decode_new_of(packet);
  auto dune_new = [&] {
    std::unique_ptr<DUNE::IMC::Message> m(DUNE::IMC::Packet::deserialize(packet.data(), n));
    sink = m->getId();
  };
  // Decoded once first, so that the encode rows encode the same message.
  auto ours_into = imc::make_message(dune_into->getId());
  if (!ours_into || imc::decode(packet, *ours_into).code != imc::Errc::ok) {
    std::fprintf(stderr, "imc-bench: the packet does not decode\n");
    std::exit(1);
  }
  auto ours_reused = [&] {
    sink = static_cast<std::uint32_t>(imc::decode(packet, *ours_into).code);
  };
  // DUNE's decoder appends a packet's list elements to the ones a message
  // already has, so its message is cleared first (which frees those).
  auto dune_reused = [&] {
    dune_into->clear();
    sink = DUNE::IMC::Packet::deserialize(packet.data(), n, dune_into.get())->getId();
  };
  std::vector<std::uint8_t> out;
  auto ours_encode = [&] { sink = static_cast<std::uint32_t>(imc::encode(*ours_into, out).code); };
  auto dune_encode = [&] { sink = dune_serialize(); };
  return interleaved(
      seconds,
      {"floor (copy + CRC-16)", "decode (new msg)", "DUNE decode (new msg)", "decode (reused msg)",
       "DUNE decode (reused, cleared)", "encode", "DUNE encode"},
      floor, ours_new, dune_new, ours_reused, dune_reused, ours_encode, dune_encode);
}
#endif

/// The median over the rounds of row i's time over row j's, and the middle half's spread.
struct Ratio {
  double median, low, high;
};
Ratio ratio_of(const std::vector<Series>& series, std::size_t i, std::size_t j) {
  std::vector<double> ratio;
  for (std::size_t r = 0; r < series[i].ns.size(); ++r)
    ratio.push_back(series[i].ns[r] / series[j].ns[r]);
  return {quantile(ratio, 0.5), quantile(ratio, 0.25), quantile(ratio, 0.75)};
}

/// "goal 1.30x floor: met" and the like, or nothing for a row without a goal.
/// A goal against the floor is given against both floors: today's (row 0),
/// and the one the goal was set with (the last row: the table CRC).
void print_goal(const std::vector<Series>& series, std::size_t i, Goal goal) {
  if (goal.ratio == 0) return;
  const Ratio r = ratio_of(series, i, goal.of);
  if (goal.of == 0) {
    const Ratio t = ratio_of(series, i, series.size() - 1);
    std::printf("  goal %.2fx floor: %s; %.2fx the goals' floor: %s", goal.ratio,
                r.median <= goal.ratio ? "met" : "MISSED", t.median,
                t.median <= goal.ratio ? "met" : "MISSED");
  } else
    std::printf("  %.2fx of \"%s\" (middle half %.2f-%.2f), goal %.2fx: %s", r.median,
                series[goal.of].what, r.low, r.high, goal.ratio,
                r.median <= goal.ratio ? "met" : "MISSED");
}

void report(const char* name, std::size_t size, const std::vector<Series>& series,
            const std::vector<Goal>& goals) {
  std::printf("%s (%zu-byte packet; %zu rounds)\n", name, size, series[0].ns.size());
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    const Ratio r = ratio_of(series, i, 0);
    const double ns = quantile(s.ns, 0.5);
    const double per_s = 1e9 / ns;
    std::printf("  %-34s %9.1f ns  %12.0f /s  %8.1f MB/s  %5.2fx floor (middle half %.2f-%.2f)",
                s.what, ns, per_s, per_s * static_cast<double>(size) / 1e6, r.median, r.low,
                r.high);
    print_goal(series, i, i < goals.size() ? goals[i] : Goal{});
    std::printf("\n");
  }
}

/// Each decode goal against the floor in nanoseconds, beside the lengths' chain (the
/// row of by_hand::lengths): a goal under it is out of reach of any decoder
/// that reads each length before it knows where the next field starts.
void report_chain(const std::vector<Series>& series, const std::vector<Goal>& goals) {
  std::size_t row = 0;
  while (row < series.size() && std::strcmp(series[row].what, lengths_row) != 0)
    ++row;
  if (row == series.size()) return;
  const double chain = quantile(series[row].ns, 0.5);
  const double today = quantile(series[0].ns, 0.5);
  const double then = quantile(series.back().ns, 0.5);
  std::printf("  the lengths' chain, %.1f ns, beside each decode goal against the floor, in ns:\n",
              chain);
  for (std::size_t i = 0; i < goals.size() && i < series.size(); ++i) {
    // An encoder knows every length before it writes: no chain of loads.
    if (goals[i].ratio == 0 || goals[i].of != 0 || std::strstr(series[i].what, "encode")) continue;
    const double a = goals[i].ratio * today;
    const double b = goals[i].ratio * then;
    std::printf("    %-34s %7.1f (today's floor: %s), %7.1f (the goals' floor: %s)\n",
                series[i].what, a, a < chain ? "under the chain" : "above it", b,
                b < chain ? "under the chain" : "above it");
  }
}

/// The CRC-16 at 128 B, 1 KiB, 64 KiB and 1 MiB: crc16 (the method it picks
/// by length and CPU) beside the table method alone, in the same rounds.
/// Goals: at least 15 GB/s from 1 KiB on; at 128 B, no slower than the table.
void report_crc(double seconds) {
  std::vector<std::uint8_t> block(1024 * 1024);
  for (std::size_t i = 0; i < block.size(); ++i)
    block[i] = static_cast<std::uint8_t>((i * 2654435761u) >> 13);
  const char check[] = "123456789";
  std::printf(
      "CRC-16/ARC (check value 0x%04X; crc16 folds with method %d: 0 table, 1 PCLMULQDQ, "
      "2 VPCLMULQDQ)\n",
      imc::crc16(reinterpret_cast<const std::uint8_t*>(check), 9),
      static_cast<int>(imc::detail::crc16_method()));
  for (const std::size_t n :
       {std::size_t{128}, std::size_t{1024}, std::size_t{64 * 1024}, block.size()}) {
    auto crc = [&] { sink = imc::crc16(block.data(), n); };
    auto table = [&] {
      sink = imc::detail::crc16_by(imc::detail::Crc16Method::table, block.data(), n);
    };
    const auto series = interleaved(seconds / 2, {"crc16", "table"}, crc, table);
    const double fast = static_cast<double>(n) / quantile(series[0].ns, 0.5);
    const double slow = static_cast<double>(n) / quantile(series[1].ns, 0.5);
    const Ratio r = ratio_of(series, 0, 1);
    std::printf(
        "  %8zu B: %6.2f GB/s (table method %5.2f GB/s; %.2fx its time, middle half "
        "%.2f-%.2f)",
        n, fast, slow, r.median, r.low, r.high);
    if (n >= 1024)
      std::printf("  goal 15 GB/s: %s\n", fast >= 15 ? "met" : "MISSED");
    else
      std::printf("  goal no slower than the table: %s\n", r.median <= 1.0 ? "met" : "MISSED");
  }
}

#if IMC_BENCH_DUNE
/// The rows of beside_dune: each beside the floor, and each of DUNE's also
/// as the time of ours it takes (the median of the rounds' own ratios).
void report_beside_dune(const char* name, const std::vector<Series>& series) {
  std::printf("%s beside DUNE (%zu rounds)\n", name, series[0].ns.size());
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    std::vector<double> floors;
    std::vector<double> ours;
    for (std::size_t r = 0; r < s.ns.size(); ++r) {
      floors.push_back(s.ns[r] / series[0].ns[r]);
      if (i % 2 == 0 && i > 0) ours.push_back(s.ns[r] / series[i - 1].ns[r]);
    }
    std::printf("  %-34s %9.1f ns  %5.2fx floor", s.what, quantile(s.ns, 0.5),
                quantile(floors, 0.5));
    if (!ours.empty())
      std::printf("  %5.2fx ours (middle half %.2f-%.2f)", quantile(ours, 0.5),
                  quantile(ours, 0.25), quantile(ours, 0.75));
    std::printf("\n");
  }
}
#endif

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 0.5;
  // "codecs": the two messages' rows only (benches/cpp/run --size runs the
  // bench built over the library's IMC_OPTIMIZE_FOR_SIZE build so).
  const bool codecs_only = argc > 2 && std::strcmp(argv[2], "codecs") == 0;

  std::size_t es_size = 0;
  std::size_t tp_size = 0;
  const auto es = measure(load_case<imc::EstimatedState>("estimated_state"), seconds, es_size);
  const auto tp = measure(load_case<imc::TrexPlan>("trex_plan"), seconds, tp_size);
  report("EstimatedState", es_size, es, goals_of<imc::EstimatedState>());
  report("TrexPlan", tp_size, tp, goals_of<imc::TrexPlan>());
  report_chain(tp, goals_of<imc::TrexPlan>());
  if (codecs_only) return 0;
#if IMC_BENCH_DUNE
  report_beside_dune(
      "EstimatedState",
      beside_dune(*imc::encode(load_case<imc::EstimatedState>("estimated_state")), seconds));
  report_beside_dune("TrexPlan",
                     beside_dune(*imc::encode(load_case<imc::TrexPlan>("trex_plan")), seconds));
#endif

  report_crc(seconds);
  return 0;
}
