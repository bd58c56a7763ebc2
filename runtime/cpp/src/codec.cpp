// The out-of-line parts of the generic codec (imc/codec.hpp), shared by every
// message type: encoding variable-length fields and inline messages; reading
// plaintext and rawdata bytes, and inline messages of a type known only at
// run time; and the one encoder and one decoder of packets not in the host's
// byte order.
#include "imc/codec.hpp"

#include <array>
#include <cstring>
#include <new>
#include <string>
#include <utility>

namespace imc::detail {

namespace {

/// The longest string a std::string holds without a heap block: 15 in
/// libstdc++ and in MSVC's library, 22 in libc++. (Zero until this file's
/// static initialisers have run: a string read before then takes assign.)
const std::size_t local_string_capacity = std::string().capacity();

/// Replaces s, which holds no heap block, by the N bytes at p (N no more
/// than local_string_capacity, so the constructor allocates nothing). With
/// N a constant, the constructor's copy is a few moves; assign would be a
/// call into the library and from there one to memcpy.
template <std::size_t N>
void construct_short(std::string& s, const std::uint8_t* p) noexcept {
  s.~basic_string();
  new (&s) std::string(reinterpret_cast<const char*>(p), N);
}

template <std::size_t... N>
constexpr std::array<void (*)(std::string&, const std::uint8_t*) noexcept, sizeof...(N)>
construct_short_table(std::index_sequence<N...>) noexcept {
  return {&construct_short<N>...};
}

/// construct_short<n> by n, for n < 16.
constexpr auto construct_short_by_size = construct_short_table(std::make_index_sequence<16>{});

/// Writes v's 2-byte length (swapped when Swap) and its bytes at p; returns the end.
template <bool Swap, class Bytes>
std::uint8_t* write_sized(std::uint8_t* p, const Bytes& v) noexcept {
  store(p, Swap, static_cast<std::uint16_t>(v.size()));
  copy_short(p + 2, reinterpret_cast<const std::uint8_t*>(v.data()), v.size());
  return p + 2 + v.size();
}

}  // namespace

std::uint8_t* encode_text(std::uint8_t* p, const std::string& v) noexcept {
  return write_sized<false>(p, v);
}

std::uint8_t* encode_bytes(std::uint8_t* p, const std::vector<std::uint8_t>& v) noexcept {
  return write_sized<false>(p, v);
}

bool encode_inline(Writer& w, const InlineBase& h, const char* where) noexcept {
  return encode_nested(w, h, where);
}

void read_bytes(std::string& out, const std::uint8_t* p, std::size_t n) {
  if (out.size() == n) {
    copy_short(reinterpret_cast<std::uint8_t*>(&out[0]), p, n);
  } else if (n < construct_short_by_size.size() && n <= local_string_capacity &&
             out.capacity() <= local_string_capacity) {
    construct_short_by_size[n](out, p);  // out has no heap block to keep
  } else {
    out.assign(reinterpret_cast<const char*>(p), n);
  }
}

void read_bytes(std::vector<std::uint8_t>& out, const std::uint8_t* p, std::size_t n) {
  if (out.size() == n) {
    copy_short(out.data(), p, n);
  } else {
    out.assign(p, p + n);
  }
}

bool decode_dynamic_inline(Reader& r, InlineBase& h, std::uint16_t id, const char* where) {
  std::unique_ptr<Message>& ptr = InlineAccess::ptr(h);
  if (id == null_message_id) {
    ptr.reset();
    return true;
  }
  if (!ptr || ptr->message_id() != id) {
    ptr = make_message(id);
    if (!ptr) return r.fail(Errc::bad_inline, where);
  }
  return decode_nested(r, *ptr, where);
}

namespace {

/// Reads each field through the reader, which swaps every multi-byte value:
/// the decoder of a packet not in the host's byte order. Its checks come in
/// the order of the generated decoders' (a list's count before its elements;
/// an inline id's type, then the depth), so both fail with the same errors.
class SwappedDecoder final : public FieldVisitor {
 public:
  explicit SwappedDecoder(Reader& r) noexcept : r_(r) {}

  bool field(const char* name, std::int8_t& v) override { return r_.get(v, name); }
  bool field(const char* name, std::uint8_t& v) override { return r_.get(v, name); }
  bool field(const char* name, std::int16_t& v) override { return r_.get(v, name); }
  bool field(const char* name, std::uint16_t& v) override { return r_.get(v, name); }
  bool field(const char* name, std::int32_t& v) override { return r_.get(v, name); }
  bool field(const char* name, std::uint32_t& v) override { return r_.get(v, name); }
  bool field(const char* name, std::int64_t& v) override { return r_.get(v, name); }
  bool field(const char* name, float& v) override { return r_.get(v, name); }
  bool field(const char* name, double& v) override { return r_.get(v, name); }
  bool field(const char* name, std::string& v) override { return sized(name, v); }
  bool field(const char* name, std::vector<std::uint8_t>& v) override { return sized(name, v); }

  bool field(const char* name, InlineRef v) override { return nested(name, v.handle, v.allows); }

  bool field(const char* name, ListRef& list) override {
    std::uint16_t count = 0;
    if (!r_.get(count, name)) return false;
    if (r_.remaining() / 2 < count) return r_.fail(Errc::bad_payload, name);
    list.resize(count);
    const auto allows = [&list](std::uint16_t id) { return list.allows(id); };
    for (std::size_t i = 0; i < count; ++i) {
      if (!nested(name, list.at(i), allows)) return false;
    }
    return true;
  }

 private:
  /// An inline message's id, then its fields, into the message h holds when
  /// it is of that type already (a reused message). The nested message's
  /// decode_fields comes back here: the reader swaps.
  template <class Allows>
  bool nested(const char* name, InlineBase& h, Allows allows) {
    std::uint16_t id = 0;
    if (!r_.get(id, name)) return false;
    if (id != null_message_id && !allows(id)) return r_.fail(Errc::bad_inline, name);
    return decode_dynamic_inline(r_, h, id, name);
  }

  template <class Bytes>
  bool sized(const char* name, Bytes& out) {
    std::uint16_t n = 0;
    if (!r_.get(n, name)) return false;
    if (r_.remaining() < n) return r_.fail(Errc::bad_payload, name);
    read_bytes(out, r_.position(), n);
    r_.skip(n);
    return true;
  }

  Reader& r_;
};

}  // namespace

bool decode_swapped(Reader& r, Message& m) {
  SwappedDecoder d(r);
  return m.visit_fields(d);
}

namespace {

/// Writes each field through the writer, which swaps every multi-byte value:
/// the encoder of a packet not in the host's byte order. It only reads the
/// fields.
class SwappedEncoder final : public FieldVisitor {
 public:
  explicit SwappedEncoder(Writer& w) noexcept : w_(w) {}

  bool field(const char*, std::int8_t& v) override { return put(v); }
  bool field(const char*, std::uint8_t& v) override { return put(v); }
  bool field(const char*, std::int16_t& v) override { return put(v); }
  bool field(const char*, std::uint16_t& v) override { return put(v); }
  bool field(const char*, std::int32_t& v) override { return put(v); }
  bool field(const char*, std::uint32_t& v) override { return put(v); }
  bool field(const char*, std::int64_t& v) override { return put(v); }
  bool field(const char*, float& v) override { return put(v); }
  bool field(const char*, double& v) override { return put(v); }
  bool field(const char*, std::string& v) override { return sized(v); }
  bool field(const char*, std::vector<std::uint8_t>& v) override { return sized(v); }

  bool field(const char* name, InlineRef v) override {
    // The nested message's encode_fields comes back here: the writer swaps.
    return encode_inline(w_, v.handle, name);
  }

  bool field(const char* name, ListRef& list) override {
    const std::size_t count = list.size();
    w_.put(static_cast<std::uint16_t>(count));
    for (std::size_t i = 0; i < count; ++i) {
      if (!encode_inline(w_, list.at(i), name)) return false;
    }
    return true;
  }

 private:
  template <class T>
  bool put(T v) noexcept {
    w_.put(v);
    return true;
  }

  template <class Bytes>
  bool sized(const Bytes& v) noexcept {
    w_.seek(write_sized<true>(w_.position(), v));
    return true;
  }

  Writer& w_;
};

}  // namespace

bool encode_swapped(Writer& w, const Message& m) noexcept {
  SwappedEncoder e(w);
  // The encoder only reads the fields (see Message::visit_fields).
  return const_cast<Message&>(m).visit_fields(e);
}

}  // namespace imc::detail
