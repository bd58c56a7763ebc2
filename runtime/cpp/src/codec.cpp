// The out-of-line parts of the generic codec (imc/codec.hpp), shared by every
// message type: encoding variable-length fields and inline messages; reading
// plaintext and rawdata bytes, and inline messages of a type known only at
// run time.
#include "imc/codec.hpp"

#include <cstring>

namespace imc::detail {

namespace {

/// Copies n bytes, sizeof(Word) <= n <= 2 * sizeof(Word), as two Word moves
/// that overlap in the middle.
template <class Word>
inline void copy_two_words(std::uint8_t* to, const std::uint8_t* from, std::size_t n) noexcept {
  Word head;
  Word tail;
  std::memcpy(&head, from, sizeof(Word));
  std::memcpy(&tail, from + n - sizeof(Word), sizeof(Word));
  std::memcpy(to, &head, sizeof(Word));
  std::memcpy(to + n - sizeof(Word), &tail, sizeof(Word));
}

/// Copies n bytes; up to 16 of them without a call to memcpy (most strings are short).
inline void copy_short(std::uint8_t* to, const std::uint8_t* from, std::size_t n) noexcept {
  if (n > 16) {
    std::memcpy(to, from, n);
  } else if (n >= 8) {
    copy_two_words<std::uint64_t>(to, from, n);
  } else if (n >= 4) {
    copy_two_words<std::uint32_t>(to, from, n);
  } else if (n != 0) {
    to[0] = from[0];
    to[n / 2] = from[n / 2];
    to[n - 1] = from[n - 1];
  }
}

template <class Bytes>
std::uint8_t* write_sized(std::uint8_t* p, bool swap, const Bytes& v) noexcept {
  store(p, swap, static_cast<std::uint16_t>(v.size()));
  copy_short(p + 2, reinterpret_cast<const std::uint8_t*>(v.data()), v.size());
  return p + 2 + v.size();
}

}  // namespace

std::uint8_t* encode_text(std::uint8_t* p, bool swap, const std::string& v) noexcept {
  return write_sized(p, swap, v);
}

std::uint8_t* encode_bytes(std::uint8_t* p, bool swap,
                           const std::vector<std::uint8_t>& v) noexcept {
  return write_sized(p, swap, v);
}

bool encode_inline(Writer& w, const InlineBase& h, const char* where) noexcept {
  return encode_nested(w, h.get(), where);
}

void read_bytes(std::string& out, const std::uint8_t* p, std::size_t n) {
  if (out.size() == n) {
    copy_short(reinterpret_cast<std::uint8_t*>(&out[0]), p, n);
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
  if (!r.enter(where)) return false;
  const bool ok = ptr->decode_fields(r);
  r.leave();
  return ok;
}

}  // namespace imc::detail
