// The generic field-wise codec behind every generated message type. A message
// type lists its fields once, in for_each_field(self, visit); the functions
// here walk that list to size, encode, decode, compare and visit it. Included
// by the generated sources only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "imc/message.hpp"
#include "imc/wire.hpp"

namespace imc::detail {

struct InlineAccess {
  static std::unique_ptr<Message>& ptr(InlineBase& h) noexcept { return h.ptr_; }
};

template <class T>
struct IsInline : std::false_type {};
template <class T>
struct IsInline<Inline<T>> : std::true_type {};
template <class G>
struct IsInline<InlineOf<G>> : std::true_type {};

// --- size -------------------------------------------------------------------

inline std::size_t inline_size(const InlineBase& v) noexcept {
  return 2 + (v ? v.get()->payload_size() : 0);
}

template <class T>
std::size_t wire_size(const T& value) noexcept {
  if constexpr (IsInline<T>::value) {
    return inline_size(value);
  } else {
    static_assert(is_scalar_v<T>);
    return sizeof(T);
  }
}
inline std::size_t wire_size(const std::string& v) noexcept {
  return 2 + v.size();
}
inline std::size_t wire_size(const std::vector<std::uint8_t>& v) noexcept {
  return 2 + v.size();
}
template <class H>
std::size_t wire_size(const std::vector<H>& list) noexcept {
  std::size_t n = 2;
  for (const InlineBase& h : list)
    n += inline_size(h);
  return n;
}

struct SizeVisitor {
  std::size_t size = 0;
  template <class T>
  IMC_ALWAYS_INLINE bool operator()(const char*, const T& value) noexcept {
    size += wire_size(value);
    return true;
  }
};

template <class M>
std::size_t payload_size(const M& m) noexcept {
  if constexpr (M::IS_FIXED) {
    return M::MIN_SIZE;
  } else {
    SizeVisitor v;
    M::for_each_field(m, v);
    return v.size;
  }
}

// --- encode -----------------------------------------------------------------

// Out of line (src/codec.cpp), so that each message's codec stays small to compile.
void encode_text(Writer& w, const std::string& v) noexcept;
void encode_bytes(Writer& w, const std::vector<std::uint8_t>& v) noexcept;
bool encode_inline(Writer& w, const InlineBase& h, const char* where) noexcept;

struct EncodeVisitor {
  Writer& w;
  template <class T>
  IMC_ALWAYS_INLINE bool operator()(const char* name, const T& value) noexcept {
    if constexpr (IsInline<T>::value) {
      return encode_inline(w, value, name);
    } else {
      w.put(value);
      return true;
    }
  }
  IMC_ALWAYS_INLINE bool operator()(const char*, const std::string& v) noexcept {
    encode_text(w, v);
    return true;
  }
  IMC_ALWAYS_INLINE bool operator()(const char*, const std::vector<std::uint8_t>& v) noexcept {
    encode_bytes(w, v);
    return true;
  }
  template <class H>
  IMC_ALWAYS_INLINE bool operator()(const char* name, const std::vector<H>& list) noexcept {
    w.put(static_cast<std::uint16_t>(list.size()));
    for (const InlineBase& h : list) {
      if (!encode_inline(w, h, name)) return false;
    }
    return true;
  }
};

/// For messages of fixed size: plain writes through a local cursor.
struct EncodeFixedVisitor {
  std::uint8_t* p;
  bool swap;
  template <class T>
  IMC_ALWAYS_INLINE bool operator()(const char*, const T& value) noexcept {
    store(p, swap, value);
    p += sizeof(T);
    return true;
  }
};

template <class M>
bool encode_fields(Writer& w, const M& m) noexcept {
  if constexpr (M::IS_FIXED) {
    EncodeFixedVisitor v{w.position(), w.swaps()};
    M::for_each_field(m, v);
    w.skip(M::MIN_SIZE);
    return true;
  } else {
    return M::for_each_field(m, EncodeVisitor{w});
  }
}

// --- decode -----------------------------------------------------------------
//
// Header-only, so that a message's decoder is one function with its fields'
// reads inlined; a nested message of a known type is a direct call. Bounds: the bytes
// every field before the first inline message takes at least are checked
// once, up front (only bad_payload can happen before that field, so checking
// them early changes no error's kind); a length is then checked together with
// the fixed bytes after it, and past the first inline message each field
// checks for itself.

/// The bytes a field of type T takes at least: a scalar its size; a
/// plaintext, rawdata, inline message or message-list its u16 length, id or count.
template <class T>
constexpr std::size_t min_wire_size() noexcept {
  if constexpr (is_scalar_v<T>) {
    return sizeof(T);
  } else {
    return 2;
  }
}

/// Sums min_wire_size over the fields up to the first inline message or
/// message-list (its id or count included). The compiler folds it to a constant.
struct PrefixSizeVisitor {
  std::size_t size = 0;
  template <class T>
  IMC_ALWAYS_INLINE bool operator()(const char*, const T&) noexcept {
    size += min_wire_size<T>();
    return !IsInline<T>::value;
  }
  IMC_ALWAYS_INLINE bool operator()(const char*, const std::vector<std::uint8_t>&) noexcept {
    size += 2;
    return true;
  }
  template <class H>
  IMC_ALWAYS_INLINE bool operator()(const char*, const std::vector<H>&) noexcept {
    size += 2;
    return false;
  }
};

/// Copies n bytes; up to 16 of them without a call (most strings are short).
inline void copy_bytes(void* to, const std::uint8_t* from, std::size_t n) noexcept {
  auto* d = static_cast<std::uint8_t*>(to);
  if (n > 16) {
    std::memcpy(d, from, n);
  } else if (n >= 8) {  // two 8-byte moves that overlap in the middle
    std::uint64_t head;
    std::uint64_t tail;
    std::memcpy(&head, from, 8);
    std::memcpy(&tail, from + n - 8, 8);
    std::memcpy(d, &head, 8);
    std::memcpy(d + n - 8, &tail, 8);
  } else if (n >= 4) {
    std::uint32_t head;
    std::uint32_t tail;
    std::memcpy(&head, from, 4);
    std::memcpy(&tail, from + n - 4, 4);
    std::memcpy(d, &head, 4);
    std::memcpy(d + n - 4, &tail, 4);
  } else if (n != 0) {
    d[0] = from[0];
    d[n / 2] = from[n / 2];
    d[n - 1] = from[n - 1];
  }
}

/// Out of line (src/codec.cpp): the bytes into a string or vector of another size.
void assign_bytes(std::string& out, const std::uint8_t* p, std::size_t n);
void assign_bytes(std::vector<std::uint8_t>& out, const std::uint8_t* p, std::size_t n);

/// Reads an inline message of any type the field allows (out of line: it
/// makes the message by id and decodes it through its virtual decode_fields).
/// Reuses the message h holds when it is of the same type.
bool decode_dynamic_inline(Reader& r, InlineBase& h, std::uint16_t id, const char* where);

/// An inline message of group G (or any message) whose id, read already, is `id`.
template <class G>
bool decode_inline(Reader& r, InlineOf<G>& h, std::uint16_t id, const char* where) {
  if (id != null_message_id && !G::allows(id)) return r.fail(Errc::bad_inline, where);
  return decode_dynamic_inline(r, h, id, where);
}

/// An inline message of the one type T whose id, read already, is `id`,
/// reusing the T that h holds. T is final, so its decode_fields is a direct
/// call (not inlined: nested decoders built into every message that holds
/// them would cost more compile time than the call costs).
template <class T>
bool decode_inline(Reader& r, Inline<T>& h, std::uint16_t id, const char* where) {
  std::unique_ptr<Message>& ptr = InlineAccess::ptr(h);
  if (id == null_message_id) {
    ptr.reset();
    return true;
  }
  if (id != T::ID) return r.fail(Errc::bad_inline, where);
  if (!ptr) ptr = T::create();  // an Inline<T> holds a T or nothing
  if (!r.enter(where)) return false;
  const bool ok = static_cast<T&>(*ptr).decode_fields(r);
  r.leave();
  return ok;
}

/// Decodes the fields of a message of variable size. It reads through a
/// cursor of its own, which the compiler keeps in a register (the reader's
/// would be reloaded after every string copy), and hands it to the reader
/// for nested messages. Its functions are forced inline, so that a message's
/// decoder is one function and the visitor lives in registers.
struct DecodeVisitor {
  Reader& r;
  const std::uint8_t* p;    ///< the next field's first byte
  const std::uint8_t* end;  ///< the payload's end
  bool swap;                ///< the reader's byte order
  std::size_t known;        ///< bytes from p checked to be there already

  DecodeVisitor(Reader& reader, std::size_t checked) noexcept
      : r(reader), p(reader.position()), end(reader.end()), swap(reader.swaps()), known(checked) {}

  IMC_ALWAYS_INLINE std::size_t remaining() const noexcept {
    return static_cast<std::size_t>(end - p);
  }

  /// Makes sure the next n bytes are there: checked up front, or now.
  IMC_ALWAYS_INLINE bool need(std::size_t n, const char* where) noexcept {
    if (known >= n) {
      known -= n;
      return true;
    }
    known = 0;
    return remaining() >= n || r.fail(Errc::bad_payload, where);
  }

  template <class T>
  IMC_ALWAYS_INLINE void take(T& value) noexcept {
    load(p, swap, value);
    p += sizeof(T);
  }

  template <class T>
  IMC_ALWAYS_INLINE bool operator()(const char* name, T& value) {
    if (!need(min_wire_size<T>(), name)) return false;
    if constexpr (IsInline<T>::value) {
      std::uint16_t id = 0;
      take(id);
      r.seek(p);
      const bool ok = decode_inline(r, value, id, name);
      p = r.position();
      return ok;
    } else if constexpr (std::is_enum_v<T>) {  // read as its integer: fewer instantiations
      std::underlying_type_t<T> raw{};
      take(raw);
      value = static_cast<T>(raw);
      return true;
    } else {
      take(value);
      return true;
    }
  }
  IMC_ALWAYS_INLINE bool operator()(const char* name, std::string& v) { return sized(name, v); }
  IMC_ALWAYS_INLINE bool operator()(const char* name, std::vector<std::uint8_t>& v) {
    return sized(name, v);
  }
  template <class H>
  IMC_ALWAYS_INLINE bool operator()(const char* name, std::vector<H>& list) {
    if (!need(2, name)) return false;
    std::uint16_t count = 0;
    take(count);
    // Every element takes at least its 2-byte id: a count the payload can't
    // hold is refused before any element is read.
    if (remaining() / 2 < count) return r.fail(Errc::bad_payload, name);
    list.resize(count);
    r.seek(p);
    for (H& h : list) {
      std::uint16_t id = 0;
      if (!r.get(id, name) || !decode_inline(r, h, id, name)) return false;
    }
    p = r.position();
    return true;
  }

 private:
  /// A plaintext or rawdata: its u16 length, then as many bytes, which must
  /// leave the `known` bytes after them. Into a string or vector of that size
  /// already (a reused message), it is just the copy.
  template <class Bytes>
  IMC_ALWAYS_INLINE bool sized(const char* name, Bytes& out) {
    if (!need(2, name)) return false;
    std::uint16_t n = 0;
    take(n);
    if (remaining() - known < n) return r.fail(Errc::bad_payload, name);
    if (out.size() != n) {
      assign_bytes(out, p, n);
    } else if (n != 0) {
      copy_bytes(&out[0], p, n);
    }
    p += n;
    return true;
  }
};

/// For messages of fixed size: one bounds check, then plain reads through a
/// local cursor (which the compiler keeps in a register).
struct DecodeFixedVisitor {
  const std::uint8_t* p;
  bool swap;
  template <class T>
  IMC_ALWAYS_INLINE bool operator()(const char*, T& value) noexcept {
    load(p, swap, value);
    p += sizeof(T);
    return true;
  }
};

template <class M>
bool decode_fields(Reader& r, M& m) {
  if constexpr (M::IS_FIXED) {
    if (r.remaining() < M::MIN_SIZE) return r.fail(Errc::bad_payload, M::ABBREV.data());
    DecodeFixedVisitor v{r.position(), r.swaps()};
    M::for_each_field(m, v);
    r.skip(M::MIN_SIZE);
    return true;
  } else {
    PrefixSizeVisitor prefix;
    M::for_each_field(m, prefix);
    if (r.remaining() < prefix.size) return r.fail(Errc::bad_payload, M::ABBREV.data());
    DecodeVisitor v(r, prefix.size);
    const bool ok = M::for_each_field(m, v);
    r.seek(v.p);
    return ok;
  }
}

// --- visitors ---------------------------------------------------------------

template <class H>
class VectorListRef final : public ListRef {
 public:
  explicit VectorListRef(std::vector<H>& v) : v_(v) {}
  std::size_t size() const noexcept override { return v_.size(); }
  const InlineBase& at(std::size_t i) const noexcept override { return v_[i]; }
  void resize(std::size_t n) override { v_.resize(n); }
  void set(std::size_t i, std::unique_ptr<Message> m) override {
    InlineAccess::ptr(v_[i]) = std::move(m);
  }
  bool allows(std::uint16_t id) const noexcept override { return H::allows(id); }

 private:
  std::vector<H>& v_;
};

struct DynamicVisitor {
  FieldVisitor& v;
  template <class T>
  bool operator()(const char* name, T& value) {
    if constexpr (std::is_enum_v<T>) {
      auto raw = static_cast<std::underlying_type_t<T>>(value);
      bool ok = v.field(name, raw);
      value = static_cast<T>(raw);
      return ok;
    } else if constexpr (IsInline<T>::value) {
      return v.field(name, InlineRef{value, &T::allows});
    } else {
      return v.field(name, value);
    }
  }
  template <class H>
  bool operator()(const char* name, std::vector<H>& list) {
    VectorListRef<H> ref(list);
    return v.field(name, ref);
  }
  bool operator()(const char* name, std::vector<std::uint8_t>& bytes) {
    return v.field(name, bytes);
  }
};

template <class M>
bool visit_fields(M& m, FieldVisitor& v) {
  return M::for_each_field(m, DynamicVisitor{v});
}

}  // namespace imc::detail
