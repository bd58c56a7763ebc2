// The cpp conformance testee: one JSON request per line on stdin, one JSON
// reply per line on stdout (see ../shared/ARCHITECTURE.md).
//   {"op":"info"}
//   {"op":"describe"}
//   {"op":"decode","hex":"54fe...","strict":false}
//   {"op":"encode","message":M,"byte_order":"little"}
//   {"op":"frame","hex":"...","chunk":N}   (imc::framing::Framer, N bytes at a time)
//   {"op":"view","hex":"54fe...","strict":false}   (imc::view::parse, then to_owned)
// Every line gets a reply; a line that is not a request is a bad_value reply.
// Each packet that decodes is also decoded into a message kept from the last
// packet of the same id (storage reused); a difference is a bad_value reply.
#include <algorithm>
#include <cstring>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "imc/imc.hpp"
#include "imc/json.hpp"
#include "imc/spec.hpp"
#include "imc/views.hpp"
#if __has_include("imc_describe_table.hpp")
// IMC_TESTEE_MESSAGE_TYPES(X): every message type of the generated library,
// written by conformance/backends/cpp.py from the generated headers.
#include "imc_describe_table.hpp"
#endif

namespace {

namespace json = imc::json;

std::string error_reply(imc::Error e) {
  std::string out = "{\"ok\":false,\"error\":";
  json::write_string(out, imc::error_name(e.code));
  out += ",\"detail\":";
  json::write_string(out, e.detail);
  out += '}';
  return out;
}

std::string info() {
  std::string out = "{\"ok\":true,\"backend\":\"cpp\",\"spec_md5\":";
  json::write_string(out, imc::spec::md5);
  out += ",\"messages\":" + std::to_string(imc::spec::message_count) + '}';
  return out;
}

/// A message per id, decoded into again by every decode of that id.
std::unordered_map<std::uint16_t, std::unique_ptr<imc::Message>> reused;

std::string decode(const json::Value& request) {
  const json::Value* hex = request.find("hex");
  const json::Value* strict = request.find("strict");
  std::vector<std::uint8_t> bytes;
  if (hex == nullptr || !hex->is_string() || !json::read_hex(hex->text(), bytes)) {
    return error_reply({imc::Errc::bad_value, "hex: not a string of hex digits"});
  }
  imc::DecodeOptions options;
  if (strict != nullptr) {
    if (!strict->is_bool()) return error_reply({imc::Errc::bad_value, "strict: not a boolean"});
    options.strict = strict->boolean();
  }
  auto message = imc::decode(bytes, options);
  if (!message) return error_reply(message.error());
  // The same packet decoded into a message kept from the last decode of this
  // id (other lengths, list sizes and nulls), whose storage is reused, must
  // come out equal: that path is not the new message's.
  std::unique_ptr<imc::Message>& kept = reused[(*message)->message_id()];
  if (!kept) kept = imc::make_message((*message)->message_id());
  if (imc::Error e = imc::decode(bytes, *kept, options); e || !(*kept == **message)) {
    return error_reply({imc::Errc::bad_value, "testee: decoding into a reused message differs"});
  }
  std::string text;
  json::write_message(text, **message);
  // the message as an object, then the same text as a string: the runner
  // compares the text byte for byte with every other backend's
  std::string out = "{\"ok\":true,\"message\":" + text + ",\"json\":";
  json::write_string(out, text);
  out += '}';
  return out;
}

/// A text of every field of a message (floats by their bits, bytes in hex),
/// written alike from an owning message (Owned) and from a view (Viewed).
void put_hex(std::string& out, const void* data, std::size_t n) {
  json::write_hex(out, static_cast<const std::uint8_t*>(data), n);
}

template <class T>
void put_number(std::string& out, T v) {
  if constexpr (std::is_floating_point_v<T>) {
    put_hex(out, &v, sizeof v);
    out += sizeof v == 4 ? "f" : "d";
  } else if constexpr (std::is_signed_v<T>) {
    out += std::to_string(static_cast<long long>(v));
  } else {
    out += std::to_string(static_cast<unsigned long long>(v));
  }
}

class Owned final : public imc::FieldVisitor {
 public:
  explicit Owned(std::string& out) : out_(out) {}
  void message(imc::Message* m) {
    if (m == nullptr) {
      out_ += "null";
      return;
    }
    out_ += m->message_abbrev();
    out_ += '{';
    m->visit_fields(*this);
    out_ += '}';
  }
  bool field(const char* n, std::int8_t& v) override { return number(n, v); }
  bool field(const char* n, std::uint8_t& v) override { return number(n, v); }
  bool field(const char* n, std::int16_t& v) override { return number(n, v); }
  bool field(const char* n, std::uint16_t& v) override { return number(n, v); }
  bool field(const char* n, std::int32_t& v) override { return number(n, v); }
  bool field(const char* n, std::uint32_t& v) override { return number(n, v); }
  bool field(const char* n, std::int64_t& v) override { return number(n, v); }
  bool field(const char* n, float& v) override { return number(n, v); }
  bool field(const char* n, double& v) override { return number(n, v); }
  bool field(const char* n, std::string& v) override {
    name(n);
    put_hex(out_, v.data(), v.size());
    return true;
  }
  bool field(const char* n, std::vector<std::uint8_t>& v) override {
    name(n);
    put_hex(out_, v.data(), v.size());
    return true;
  }
  bool field(const char* n, imc::InlineRef v) override {
    name(n);
    message(v.handle.get());
    return true;
  }
  bool field(const char* n, imc::ListRef& v) override {
    name(n);
    out_ += '[';
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i > 0) out_ += ',';
      message(v.get(i));
    }
    out_ += ']';
    return true;
  }

 private:
  void name(const char* n) {
    out_ += n;
    out_ += '=';
  }
  template <class T>
  bool number(const char* n, T v) {
    name(n);
    put_number(out_, v);
    out_ += ';';
    return true;
  }
  std::string& out_;
};

template <class T>
struct IsList : std::false_type {};
template <class V>
struct IsList<imc::view::List<V>> : std::true_type {};

struct Viewed {
  std::string& out;
  template <class T>
  bool operator()(const char* n, const T& v) {
    out += n;
    out += '=';
    put(v);
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) out += ';';
    return true;
  }
  template <class T>
  void put(const T& v) {
    if constexpr (std::is_enum_v<T>) {
      put_number(out, static_cast<std::underlying_type_t<T>>(v));
    } else if constexpr (std::is_arithmetic_v<T>) {
      put_number(out, v);
    } else if constexpr (std::is_same_v<T, std::string_view>) {
      put_hex(out, v.data(), v.size());
    } else if constexpr (std::is_same_v<T, imc::ByteView>) {
      put_hex(out, v.data(), v.size());
    } else if constexpr (std::is_same_v<T, imc::view::Any>) {
      if (!v) {
        out += "null";
      } else if (!imc::views::with_view(v, [&](const auto& typed) {
                   put(typed);
                   return true;
                 })) {
        out += "?";
      }
    } else if constexpr (IsList<T>::value) {
      out += '[';
      bool first = true;
      for (const auto& e : v) {
        if (!first) out += ',';
        first = false;
        put(e);
      }
      out += ']';
    } else if (!v) {
      out += "null";
    } else {
      out += T::ABBREV;
      out += '{';
      v.for_each_field(*this);
      out += '}';
    }
  }
};

/// The packet read through imc::view::parse: the same reply as decode's (the
/// message made by to_owned()), or, when the view and the decoder disagree
/// (error kind, fields read in place, the owning message, its bytes
/// re-encoded), a bad_value reply that says so.
std::string view(const json::Value& request) {
  const json::Value* hex = request.find("hex");
  const json::Value* strict = request.find("strict");
  std::vector<std::uint8_t> bytes;
  if (hex == nullptr || !hex->is_string() || !json::read_hex(hex->text(), bytes)) {
    return error_reply({imc::Errc::bad_value, "hex: not a string of hex digits"});
  }
  imc::DecodeOptions options;
  if (strict != nullptr) {
    if (!strict->is_bool()) return error_reply({imc::Errc::bad_value, "strict: not a boolean"});
    options.strict = strict->boolean();
  }
  auto packet = imc::view::parse(bytes, options);
  auto decoded = imc::decode(bytes, options);
  if (packet.error().code != decoded.error().code) {
    return error_reply({imc::Errc::bad_value, "testee: the view and the decoder disagree"});
  }
  if (!packet) return error_reply(packet.error());
  std::unique_ptr<imc::Message> owned = packet->to_owned();
  if (!owned || !(*owned == **decoded)) {
    return error_reply({imc::Errc::bad_value, "testee: to_owned() differs from decode"});
  }
  std::string in_place;
  std::string by_decode;
  Viewed{in_place}.put(packet->message);
  Owned(by_decode).message(decoded->get());
  if (in_place != by_decode) {
    return error_reply({imc::Errc::bad_value, "testee: the view's fields differ from decode's"});
  }
  const auto order = packet->swapped == (imc::host_byte_order() == imc::ByteOrder::little)
                         ? imc::ByteOrder::big
                         : imc::ByteOrder::little;
  auto again = imc::encode(*owned, order);
  const std::size_t size =
      imc::header_size + packet->message.bytes().size() + packet->extra.size() + imc::footer_size;
  if (!again || again->size() != size || std::memcmp(again->data(), bytes.data(), size) != 0) {
    return error_reply({imc::Errc::bad_value, "testee: to_owned() re-encodes to other bytes"});
  }
  std::string text;
  json::write_message(text, *owned);
  std::string out = "{\"ok\":true,\"message\":" + text + ",\"json\":";
  json::write_string(out, text);
  out += '}';
  return out;
}

#ifdef IMC_TESTEE_MESSAGE_TYPES
/// One entry of the describe reply, from the type's own constants.
template <class T>
void describe_one(std::string& out) {
  if (out.back() != '[') out += ',';
  out += "{\"id\":" + std::to_string(T::ID) + ",\"abbrev\":";
  json::write_string(out, T::ABBREV);
  out += ",\"fixed_size\":" + (T::IS_FIXED ? std::to_string(T::MIN_SIZE) : std::string("null"));
  out += ",\"min_size\":" + std::to_string(T::MIN_SIZE) + ",\"flags\":[";
  for (std::size_t i = 0; i < T::FLAGS.size(); ++i) {
    if (i > 0) out += ',';
    json::write_string(out, T::FLAGS[i]);
  }
  out += "],\"deprecated\":";
  out += T::DEPRECATED ? "true" : "false";
  out += ",\"fingerprint\":";
  std::string_view print;
  for (const auto& e : imc::spec::wire_fingerprints) {
    if (e.id == T::ID) print = e.fingerprint;
  }
  json::write_string(out, print);
  out += '}';
}
#endif

std::string describe() {
#ifdef IMC_TESTEE_MESSAGE_TYPES
  std::string out = "{\"ok\":true,\"messages\":[";
#define IMC_TESTEE_DESCRIBE(T) describe_one<imc::T>(out);
  IMC_TESTEE_MESSAGE_TYPES(IMC_TESTEE_DESCRIBE)
#undef IMC_TESTEE_DESCRIBE
  out += "]}";
  return out;
#else
  return error_reply({imc::Errc::bad_value, "describe: built without imc_describe_table.hpp"});
#endif
}

std::string encode(const json::Value& request) {
  for (const json::Value::Member& m : request.members()) {
    if (m.key != "op" && m.key != "message" && m.key != "byte_order") {
      return error_reply({imc::Errc::bad_value, "unknown key in an encode request"});
    }
  }
  imc::ByteOrder order = imc::ByteOrder::little;
  if (const json::Value* bo = request.find("byte_order")) {
    if (bo->is_string() && bo->text() == "big") {
      order = imc::ByteOrder::big;
    } else if (!bo->is_string() || bo->text() != "little") {
      return error_reply({imc::Errc::bad_value, "byte_order: not \"little\" or \"big\""});
    }
  }
  const json::Value* m = request.find("message");
  if (m == nullptr) return error_reply({imc::Errc::bad_value, "no message"});
  auto message = json::from_value(*m);
  if (!message) return error_reply(message.error());
  auto bytes = imc::encode(**message, order);
  if (!bytes) return error_reply(bytes.error());
  std::string out = "{\"ok\":true,\"hex\":\"";
  json::write_hex(out, bytes->data(), bytes->size());
  out += "\"}";
  return out;
}

/// The events of imc::framing::Framer for the stream hex, fed chunk bytes at a
/// time (all at once without chunk).
std::string frame(const json::Value& request) {
  const json::Value* hex = request.find("hex");
  std::vector<std::uint8_t> bytes;
  if (hex == nullptr || !hex->is_string() || !json::read_hex(hex->text(), bytes)) {
    return error_reply({imc::Errc::bad_value, "hex: not a string of hex digits"});
  }
  std::size_t chunk = bytes.empty() ? 1 : bytes.size();
  if (const json::Value* c = request.find("chunk")) {
    const std::string& digits = c->text();
    const bool integer =
        c->is_number() && !digits.empty() && digits.size() <= 15 && digits[0] != '0' &&
        std::all_of(digits.begin(), digits.end(), [](char d) { return d >= '0' && d <= '9'; });
    if (!integer) return error_reply({imc::Errc::bad_value, "chunk: not an integer > 0"});
    chunk = static_cast<std::size_t>(std::stoull(digits));
  }
  imc::framing::Framer framer;
  std::vector<imc::framing::Event> events;
  for (std::size_t at = 0; at < bytes.size(); at += chunk) {
    framer.feed(bytes.data() + at, std::min(chunk, bytes.size() - at), events);
  }
  framer.finish(events);
  std::string out = "{\"ok\":true,\"events\":[";
  for (std::size_t k = 0; k < events.size(); ++k) {
    const imc::framing::Event& e = events[k];
    if (k > 0) out += ',';
    out += "{\"offset\":" + std::to_string(e.offset) + ",\"length\":" + std::to_string(e.length);
    if (e.is_packet()) {
      out += ",\"kind\":\"packet\",\"hex\":\"";
      json::write_hex(out, e.data.data(), e.data.size());
      out += "\"}";
    } else {
      out += ",\"kind\":\"skipped\",\"reason\":";
      json::write_string(out, imc::framing::skip_reason_name(e.reason));
      out += '}';
    }
  }
  out += "]}";
  return out;
}

std::string reply(const std::string& line) {
  auto request = json::parse(line);
  if (!request) return error_reply({imc::Errc::bad_value, "not a JSON request"});
  const json::Value* op = request->find("op");
  if (!request->is_object() || op == nullptr || !op->is_string()) {
    return error_reply({imc::Errc::bad_value, "no op"});
  }
  if (op->text() == "info") return info();
  if (op->text() == "describe") return describe();
  if (op->text() == "decode") return decode(*request);
  if (op->text() == "encode") return encode(*request);
  if (op->text() == "frame") return frame(*request);
  if (op->text() == "view") return view(*request);
  return error_reply({imc::Errc::bad_value, "unknown op"});
}

}  // namespace

int main() {
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::string out;
    try {
      out = reply(line);
    } catch (const std::exception&) {
      out = error_reply({imc::Errc::bad_value, "request too large"});
    }
    std::cout << out << '\n' << std::flush;
  }
  return 0;
}
