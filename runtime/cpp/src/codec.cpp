// The out-of-line parts of the generic codec (imc/codec.hpp), shared by every
// message type: encoding variable-length fields and inline messages, and
// decoding inline messages of a type known only at run time.
#include "imc/codec.hpp"

#include <cstring>

namespace imc::detail {

namespace {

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

void assign_bytes(std::string& out, const std::uint8_t* p, std::size_t n) {
  out.assign(reinterpret_cast<const char*>(p), n);
}

void assign_bytes(std::vector<std::uint8_t>& out, const std::uint8_t* p, std::size_t n) {
  out.assign(p, p + n);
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
  if (!r.enter(where)) return false;
  const bool ok = ptr->decode_fields(r);
  r.leave();
  return ok;
}

}  // namespace imc::detail
