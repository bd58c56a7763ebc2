// The out-of-line parts of the generic codec (imc/codec.hpp): variable-length
// fields and inline messages, shared by every message type.
#include "imc/codec.hpp"

#include <cstring>

namespace imc::detail {

namespace {

template <class Bytes>
bool read_sized(Reader& r, Bytes& out, const char* where) {
  std::uint16_t n = 0;
  if (!r.get(n, where)) return false;
  if (r.remaining() < n) return r.fail(Errc::bad_payload, where);
  // Same size as before (decoding into a reused message): just the copy,
  // without assign's general path.
  const auto* p = reinterpret_cast<const typename Bytes::value_type*>(r.position());
  if (out.size() == n) {
    if (n != 0) std::memcpy(&out[0], p, n);
  } else {
    out.assign(p, p + n);
  }
  r.skip(n);
  return true;
}

template <class Bytes>
void write_sized(Writer& w, const Bytes& v) noexcept {
  w.put(static_cast<std::uint16_t>(v.size()));
  w.put_bytes(v.data(), v.size());
}

}  // namespace

void encode_text(Writer& w, const std::string& v) noexcept {
  write_sized(w, v);
}

void encode_bytes(Writer& w, const std::vector<std::uint8_t>& v) noexcept {
  write_sized(w, v);
}

bool encode_inline(Writer& w, const InlineBase& h, const char* where) noexcept {
  const Message* m = h.get();
  if (m == nullptr) {
    w.put(null_message_id);
    return true;
  }
  w.put(m->message_id());
  if (!w.enter(where)) return false;
  const bool ok = m->encode_fields(w);
  w.leave();
  return ok;
}

bool decode_scalar(Reader& r, std::int8_t& v, const char* where) noexcept {
  return r.get(v, where);
}
bool decode_scalar(Reader& r, std::uint8_t& v, const char* where) noexcept {
  return r.get(v, where);
}
bool decode_scalar(Reader& r, std::int16_t& v, const char* where) noexcept {
  return r.get(v, where);
}
bool decode_scalar(Reader& r, std::uint16_t& v, const char* where) noexcept {
  return r.get(v, where);
}
bool decode_scalar(Reader& r, std::int32_t& v, const char* where) noexcept {
  return r.get(v, where);
}
bool decode_scalar(Reader& r, std::uint32_t& v, const char* where) noexcept {
  return r.get(v, where);
}
bool decode_scalar(Reader& r, std::int64_t& v, const char* where) noexcept {
  return r.get(v, where);
}
bool decode_scalar(Reader& r, float& v, const char* where) noexcept {
  return r.get(v, where);
}
bool decode_scalar(Reader& r, double& v, const char* where) noexcept {
  return r.get(v, where);
}

bool decode_text(Reader& r, std::string& v, const char* where) {
  return read_sized(r, v, where);
}

bool decode_bytes(Reader& r, std::vector<std::uint8_t>& v, const char* where) {
  return read_sized(r, v, where);
}

bool decode_inline(Reader& r, InlineBase& h, bool (*allows)(std::uint16_t) noexcept,
                   const char* where) {
  std::uint16_t id = 0;
  if (!r.get(id, where)) return false;
  std::unique_ptr<Message>& ptr = InlineAccess::ptr(h);
  if (id == null_message_id) {
    ptr.reset();
    return true;
  }
  if (!allows(id)) return r.fail(Errc::bad_inline, where);
  if (!ptr || ptr->message_id() != id) {
    ptr = make_message(id);
    if (!ptr) return r.fail(Errc::bad_inline, where);
  }
  if (!r.enter(where)) return false;
  const bool ok = ptr->decode_fields(r);
  r.leave();
  return ok;
}

bool decode_count(Reader& r, std::uint16_t& count, const char* where) noexcept {
  if (!r.get(count, where)) return false;
  if (r.remaining() / 2 < count) return r.fail(Errc::bad_payload, where);
  return true;
}

}  // namespace imc::detail
