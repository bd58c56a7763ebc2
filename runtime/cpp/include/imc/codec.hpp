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
template <class T>
struct IsInline<InlineValue<T>> : std::true_type {};
template <class G>
struct IsInline<InlineOf<G>> : std::true_type {};

/// An Inline<T> (or InlineValue<T>) whose T a field decoder reads in line, through the decoder's
/// own cursor (and encode_nested writes through encode_in_order<Swap, T>): T
/// holds no inline message, or only ones of one type each that hold none.
/// Two levels at most, so that no message's decoder grows without bound.
template <class H>
struct IsReadInLine : std::false_type {};
template <class T>
struct IsReadInLine<Inline<T>> : std::bool_constant<!T::NESTS_MESSAGES || T::NESTS_ONLY_LEAVES> {};
template <class T>
struct IsReadInLine<InlineValue<T>> : IsReadInLine<Inline<T>> {};

/// Built with AddressSanitizer, strings are read and written by their length
/// only: libc++'s and MSVC's strings tell the sanitizer that the bytes past
/// size() are not in use, and the 16-byte word would be reported as an overflow.
#if defined(__SANITIZE_ADDRESS__)
#define IMC_DETAIL_STRING_WORDS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define IMC_DETAIL_STRING_WORDS 0
#endif
#endif
#ifndef IMC_DETAIL_STRING_WORDS
#define IMC_DETAIL_STRING_WORDS 1
#endif

/// Whether s holds at least 15 characters' room (capacity() + 1 >= 16 bytes
/// from data()): always, in the three standard libraries known here, whose
/// strings keep 15 (libstdc++, MSVC's) or 22 (libc++) without a heap block;
/// elsewhere asked. Never under AddressSanitizer (above).
IMC_ALWAYS_INLINE bool holds_a_word(const std::string& s) noexcept {
#if !IMC_DETAIL_STRING_WORDS
  static_cast<void>(s);
  return false;
#elif defined(__GLIBCXX__) || defined(_LIBCPP_VERSION) || defined(_MSVC_STL_VERSION)
  static_cast<void>(s);
  return true;
#else
  return s.capacity() >= 15;
#endif
}

/// Whether s holds no heap block and so may be made anew in place, with 15
/// characters and no allocation: its capacity is the one the three standard
/// libraries known here keep in the string itself (15 in libstdc++ and MSVC's,
/// 22 in libc++ on 64-bit targets; a heap block's is always more). Never
/// under AddressSanitizer (above), nor elsewhere.
IMC_ALWAYS_INLINE bool holds_no_block(const std::string& s) noexcept {
#if IMC_DETAIL_STRING_WORDS && (defined(__GLIBCXX__) || defined(_MSVC_STL_VERSION))
  return s.capacity() == 15;
#elif IMC_DETAIL_STRING_WORDS && defined(_LIBCPP_VERSION)
  return sizeof(std::string) == 24 && s.capacity() == 22;
#else
  static_cast<void>(s);
  return false;
#endif
}

/// Reads n < 16 bytes at p into out, as long as them, when holds_a_word(out)
/// and 16 bytes from p are readable: one 16-byte word, then the terminator,
/// within the capacity() + 1 bytes the string holds (what the word puts past
/// the terminator is storage the string does not use), with no jump by length.
IMC_ALWAYS_INLINE void overwrite_by_word(std::string& out, const std::uint8_t* p,
                                         std::size_t n) noexcept {
  char* const to = out.data();  // once: the word's store may alias out
  std::memcpy(to, p, 16);
  to[n] = '\0';
}

/// Makes out anew from the n < 16 bytes at p, when holds_no_block(out) and 16
/// bytes from p are readable: made in place from 15 bytes (a constant length,
/// so the copy is two moves and no call), then cut to n.
IMC_ALWAYS_INLINE void remake_short(std::string& out, const std::uint8_t* p,
                                    std::size_t n) noexcept {
  out.~basic_string();
  ::new (static_cast<void*>(&out)) std::string(reinterpret_cast<const char*>(p), 15);
  out.erase(n);
}

// --- size -------------------------------------------------------------------
//
// A message's MIN_SIZE counts each fixed-size field and the 2-byte length,
// count or id that starts each variable-size one; its payload_size adds what
// follows those 2 bytes in each variable-size field (the generated function
// names only those fields).

/// The bytes of a variable-size field after its first 2.
inline std::size_t size_after_prefix(const std::string& v) noexcept {
  return v.size();
}
inline std::size_t size_after_prefix(const std::vector<std::uint8_t>& v) noexcept {
  return v.size();
}
inline std::size_t size_after_prefix(const InlineBase& v) noexcept {
  return v ? v.get()->payload_size() : 0;
}
template <class T>
std::size_t size_after_prefix(const Inline<T>& v) noexcept;
template <class T>
std::size_t size_after_prefix(const InlineValue<T>& v) noexcept;
template <class H>
std::size_t size_after_prefix(const std::vector<H>& list) noexcept {
  std::size_t n = 2 * list.size();
  for (const H& h : list)
    n += size_after_prefix(h);
  return n;
}

/// Adds up the payload of a message read in line (IsReadInLine) field by
/// field, where its type is complete: in line, not one virtual call per
/// list element (a TrexPlan's 60 messages were a fifth of its encode).
struct SizeVisitor {
  std::size_t n = 0;
  template <class T>
  IMC_ALWAYS_INLINE bool operator()(const char*, const T& value) noexcept {
    if constexpr (IsInline<T>::value || !is_scalar_v<T>) {
      n += 2 + size_after_prefix(value);
    } else {
      n += sizeof(T);
    }
    return true;
  }
};

/// An inline message of the one type T (m, or null): one read in line is sized in line.
template <class T>
std::size_t size_of_known(const T* m) noexcept {
  if (m == nullptr) return 0;
  if constexpr (T::IS_FIXED) {
    return T::MIN_SIZE;
  } else if constexpr (IsReadInLine<Inline<T>>::value) {
    SizeVisitor size;
    T::for_each_field(*m, size);
    return size.n;
  } else {
    return m->T::payload_size();
  }
}
template <class T>
std::size_t size_after_prefix(const Inline<T>& v) noexcept {
  return size_of_known(v.get());
}
template <class T>
std::size_t size_after_prefix(const InlineValue<T>& v) noexcept {
  return size_of_known(v.get());
}

/// The payload size of a message of variable size: base (the bytes of its
/// fixed-size fields and the 2-byte prefix of each variable-size one) and the
/// rest of each of its variable-size fields.
template <class... Variable>
std::size_t payload_size(std::size_t base, const Variable&... fields) noexcept {
  return (base + ... + size_after_prefix(fields));
}

// --- encode -----------------------------------------------------------------
//
// The encoders below are built twice, for the host's byte order and for the
// other one (Swap), so that no store tests the order: each message's
// encode_fields picks one by the writer's order, once.

// Out of line (src/codec.cpp), so that each message's codec stays small to compile.
/// Writes the 2-byte length (swapped when Swap) and the bytes at p; returns the end.
template <bool Swap>
std::uint8_t* encode_text(std::uint8_t* p, const std::string& v) noexcept;
template <bool Swap>
std::uint8_t* encode_bytes(std::uint8_t* p, const std::vector<std::uint8_t>& v) noexcept;
extern template std::uint8_t* encode_text<false>(std::uint8_t*, const std::string&) noexcept;
extern template std::uint8_t* encode_text<true>(std::uint8_t*, const std::string&) noexcept;
extern template std::uint8_t* encode_bytes<false>(std::uint8_t*,
                                                  const std::vector<std::uint8_t>&) noexcept;
extern template std::uint8_t* encode_bytes<true>(std::uint8_t*,
                                                 const std::vector<std::uint8_t>&) noexcept;
/// An inline message of a type known only at run time (a group or any):
/// detail::encode_inline, in imc/message.hpp.

template <bool Swap, class M>
bool encode_in_order(Writer& w, const M& m) noexcept;

/// An inline message: its id (or the null id), then its fields one level
/// deeper. H is InlineBase for a field of a group or of any type, whose
/// message's calls are virtual (and follow the writer's byte order), or
/// Inline<T> or InlineValue<T> for a field or list element of the one final
/// type T, whose id is then a constant;
/// only the encoders below nest those, with Swap the writer's order. When T is
/// read in line (IsReadInLine), its fields are written by encode_in_order<Swap, T>,
/// which the compiler may inline here, whatever source T's own functions are
/// in; otherwise by T's encode_fields (a direct call: T is final).
template <bool Swap = false, class H>
bool encode_nested(Writer& w, const H& h, const char* where) noexcept {
  const auto* m = h.get();
  if (m == nullptr) {
    w.put(null_message_id);
    return true;
  }
  w.put(m->message_id());
  if (!w.enter(where)) return false;
  bool ok = false;
  if constexpr (IsReadInLine<H>::value && !Swap) {
    ok = encode_in_order<false>(w, *m);
  } else {
    ok = m->encode_fields(w);
  }
  w.leave();
  return ok;
}

/// An inline message of the one type T.
template <class T>
bool encode_inline(Writer& w, const Inline<T>& h, const char* where) noexcept {
  return encode_nested(w, h, where);
}
template <class T>
bool encode_inline(Writer& w, const InlineValue<T>& h, const char* where) noexcept {
  return encode_nested(w, h, where);
}

/// An inline message from the encoders below, whose writer swaps when Swap
/// does: one read in line is written in that order here; any other by its
/// own encode_fields, which follows the writer's order.
template <bool Swap, class H>
IMC_ALWAYS_INLINE bool encode_inline_in_order(Writer& w, const H& h, const char* where) noexcept {
  if constexpr (IsReadInLine<H>::value) {
    return encode_nested<Swap>(w, h, where);
  } else {
    return encode_inline(w, h, where);
  }
}

/// Writes the fields of a message of variable size through a cursor of its
/// own, which the compiler keeps in a register (the writer's would go
/// through memory after every field), and hands it to the writer around
/// nested messages. Every multi-byte value is swapped when Swap is.
template <bool Swap>
struct EncodeVisitor {
  Writer& w;
  std::uint8_t* p;

  template <class T>
  IMC_ALWAYS_INLINE bool operator()(const char* name, const T& value) noexcept {
    if constexpr (IsInline<T>::value) {
      w.seek(p);
      const bool ok = encode_inline_in_order<Swap>(w, value, name);
      p = w.position();
      return ok;
    } else {
      store(p, Swap, value);
      p += sizeof(T);
      return true;
    }
  }
  /// A plaintext: in line when it is short and the buffer has room for a
  /// whole 16-byte word after its length (the fields after it overwrite what
  /// the word puts past its end), so that its write is two stores and not a
  /// call with a jump by length. A string holds at least capacity() + 1
  /// bytes from data(), and every library keeps 15 or more without a heap block.
  IMC_ALWAYS_INLINE bool operator()(const char*, const std::string& v) noexcept {
    constexpr std::size_t word = 16;
    const std::size_t n = v.size();
    if (IMC_LIKELY(n <= word && holds_a_word(v) &&
                   w.room(p) >= static_cast<std::ptrdiff_t>(2 + word))) {
      std::uint8_t* const at = p;
      p = at + 2 + n;
      store(at, Swap, static_cast<std::uint16_t>(n));
      std::memcpy(at + 2, v.data(), word);
    } else {
      p = encode_text<Swap>(p, v);
    }
    return true;
  }
  IMC_ALWAYS_INLINE bool operator()(const char*, const std::vector<std::uint8_t>& v) noexcept {
    p = encode_bytes<Swap>(p, v);
    return true;
  }
  template <class H>
  IMC_ALWAYS_INLINE bool operator()(const char* name, const std::vector<H>& list) noexcept {
    store(p, Swap, static_cast<std::uint16_t>(list.size()));
    w.seek(p + sizeof(std::uint16_t));
    for (const H& h : list) {
      if (!encode_inline_in_order<Swap>(w, h, name)) return false;
    }
    p = w.position();
    return true;
  }
};

/// For messages of fixed size: plain writes through a local cursor.
template <bool Swap>
struct EncodeFixedVisitor {
  std::uint8_t* p;
  template <class T>
  IMC_ALWAYS_INLINE bool operator()(const char*, const T& value) noexcept {
    store(p, Swap, value);
    p += sizeof(T);
    return true;
  }
};

/// Writes the fields of m in the host's byte order, or in the other one when
/// Swap (the writer's order).
template <bool Swap, class M>
bool encode_in_order(Writer& w, const M& m) noexcept {
  if constexpr (M::IS_FIXED) {
    EncodeFixedVisitor<Swap> v{w.position()};
    M::for_each_field(m, v);
    w.skip(M::MIN_SIZE);
    return true;
  } else {
    EncodeVisitor<Swap> v{w, w.position()};
    const bool ok = M::for_each_field(m, v);
    w.seek(v.p);
    return ok;
  }
}

/// The encoder of every message, in the writer's byte order.
template <class M>
bool encode_fields(Writer& w, const M& m) noexcept {
  if (w.swaps()) return encode_in_order<true>(w, m);
  return encode_in_order<false>(w, m);
}

// --- decode -----------------------------------------------------------------
//
// Every message's decode_fields calls decode_fields below. A message of fixed
// size is one bounds check, then plain loads. A message of variable size
// lists its fields (its decode_with) to a FieldDecoder, which reads them
// inline through a cursor of its own (plaintext and rawdata bytes are one
// call, read_bytes). A nested message of a known type that holds no inline
// message itself, or only ones that hold none (IsReadInLine), has its fields
// read in line by a decoder of the same kind, on the same cursor, which
// copies short strings in line; any other is a direct call to its
// decode_fields.
//
// Those decoders are built twice, for the host's byte order and for the other
// one (Swap), so that no load tests the order: each message's decode_fields
// picks one by the packet's order, once. A nested message that is not read in
// line follows the reader's order through its own decode_fields. In the other
// order only list elements are read in line (a call each made a big-endian
// TrexPlan 1.6x to 2.4x the host order's time; in line, 1.2x to 1.3x); an
// inline field stays one call, which keeps the extra compile work to the
// lists (about 5 % of the message sources' CPU).

/// Out of line (src/codec.cpp), so that each plaintext or rawdata field is
/// one call rather than a copy routine of its own: puts the n bytes at p into
/// out. Into a string or vector of that size already (a reused message), it
/// is just the copy.
/// A string's bytes are read as one 16-byte word where the payload, which
/// ends at `end`, has that many left.
void read_bytes(std::string& out, const std::uint8_t* p, std::size_t n, const std::uint8_t* end);
void read_bytes(std::vector<std::uint8_t>& out, const std::uint8_t* p, std::size_t n);

/// The fields of an inline message, one level deeper. M is Message for a
/// field of a group or of any type, whose decode_fields is virtual, or the
/// field's one final type, whose decode_fields is then a direct call.
template <class M>
bool decode_nested(Reader& r, M& m, const char* where) {
  if (!r.enter(where)) return false;
  const bool ok = m.decode_fields(r);
  r.leave();
  return ok;
}

// An inline message of any type the field allows: detail::decode_dynamic_inline,
// in imc/message.hpp.

/// An inline message of group G (or any message) whose id, read already, is `id`.
template <class G>
bool decode_inline(Reader& r, InlineOf<G>& h, std::uint16_t id, const char* where) {
  if (id != null_message_id && !G::allows(id)) return r.fail(Errc::bad_inline, where);
  return decode_dynamic_inline(r, h, id, where);
}

/// An inline message of the one type T whose id, read already, is `id`,
/// reusing the T that h holds. T is final, so its decode_fields is a direct call.
template <class T>
bool decode_inline(Reader& r, Inline<T>& h, std::uint16_t id, const char* where) {
  std::unique_ptr<Message>& ptr = InlineAccess::ptr(h);
  if (id == null_message_id) {
    ptr.reset();
    return true;
  }
  if (id != T::ID) return r.fail(Errc::bad_inline, where);
  if (!ptr) ptr = T::create();  // an Inline<T> holds a T or nothing
  return decode_nested(r, static_cast<T&>(*ptr), where);
}

/// The same, held by value: the T that h holds is reused, or made in place.
template <class T>
bool decode_inline(Reader& r, InlineValue<T>& h, std::uint16_t id, const char* where) {
  if (id == null_message_id) {
    h.reset();
    return true;
  }
  if (id != T::ID) return r.fail(Errc::bad_inline, where);
  T& m = h ? *h : h.emplace();
  return decode_nested(r, m, where);
}

/// The elements of a message-list, reusing the vector's elements.
template <class H>
bool decode_list(Reader& r, std::vector<H>& list, std::uint16_t count, const char* where) {
  list.resize(count);
  for (H& h : list) {
    std::uint16_t id = 0;
    if (!r.get(id, where) || !decode_inline(r, h, id, where)) return false;
  }
  return true;
}

/// Reads the fields of a message of variable size, one call per field in
/// wire order, then finish(). It reads through a cursor of its own, which
/// the compiler keeps in a register (the reader's would be reloaded after
/// every string copy), and hands it to the reader for nested messages. Its
/// functions are forced inline, so that a message's decoder is one function.
///
/// Leaf is true for the decoder that leaf() below hands a nested message read
/// in line (an inline field's or a list element's). There a string as long as
/// the one it replaces (in a reused message), with 18 bytes of payload left,
/// is copied in line as one 16-byte word, and a rawdata as long as before by
/// copy_short; any other, and every one elsewhere, is one call (read_bytes),
/// which is less code to compile. Swap: every multi-byte value is swapped
/// (the packet is not in the host's byte order).
template <bool Leaf = false, bool Swap = false>
class FieldDecoder {
 public:
  /// r reads a packet in the host's byte order (Swap false) or in the other one.
  explicit FieldDecoder(Reader& r) noexcept : r_(r), p_(r.position()), end_(r.end()) {}

  template <class T>
  IMC_ALWAYS_INLINE bool operator()(const char* name, T& value) {
    if constexpr (IsReadInLine<T>::value && !Swap) {
      std::uint16_t id = 0;
      bool entered = false;
      if (!take(id, name)) return false;
      const bool ok = leaf(value, id, name, entered);
      if (entered) r_.leave();
      return ok;
    } else if constexpr (IsInline<T>::value) {
      std::uint16_t id = 0;
      if (!take(id, name)) return false;
      r_.seek(p_);
      const bool ok = decode_inline(r_, value, id, name);
      p_ = r_.position();
      return ok;
    } else if constexpr (std::is_enum_v<T>) {
      std::underlying_type_t<T> raw{};
      if (!take(raw, name)) return false;
      value = static_cast<T>(raw);
      return true;
    } else {
      return take(value, name);
    }
  }
  IMC_ALWAYS_INLINE bool operator()(const char* name, std::string& v) { return sized(name, v); }
  IMC_ALWAYS_INLINE bool operator()(const char* name, std::vector<std::uint8_t>& v) {
    return sized(name, v);
  }
  template <class H>
  IMC_ALWAYS_INLINE bool operator()(const char* name, std::vector<H>& list) {
    std::uint16_t count = 0;
    if (!take(count, name)) return false;
    // Every element takes at least its 2-byte id: a count the payload can't
    // hold is refused before any element is read.
    if (remaining() / 2 < count) return r_.fail(Errc::bad_payload, name);
    if constexpr (IsReadInLine<H>::value) {
      // Every element is one level deeper: one depth check, at the first that
      // is not null (the lists an element holds check their own level).
      list.resize(count);
      bool entered = false;
      for (H& h : list) {
        std::uint16_t id = 0;
        if (!take(id, name) || !leaf(h, id, name, entered)) return false;
      }
      if (entered) r_.leave();
      return true;
    } else {
      r_.seek(p_);
      const bool ok = decode_list(r_, list, count, name);
      p_ = r_.position();
      return ok;
    }
  }

  /// Consecutive fields of fixed size: one bounds check for all of them, then
  /// plain loads (`name` is the first one's, for the error).
  template <class... T>
  IMC_ALWAYS_INLINE bool fixed(const char* name, T&... values) noexcept {
    static_assert((is_scalar_v<T> && ...));
    constexpr std::size_t size = (sizeof(T) + ...);
    if (remaining() < size) return r_.fail(Errc::bad_payload, name);
    (load_next(values), ...);
    return true;
  }

  /// Hands the position after the last field back to the reader.
  IMC_ALWAYS_INLINE bool finish() noexcept {
    r_.seek(p_);
    return true;
  }

 private:
  /// An inline message of the one type T, read in line (IsReadInLine), whose
  /// id (read already) is `id`, reusing the T that h holds: its fields are
  /// read by a decoder of this kind on this cursor (T::decode_with lists
  /// them). Steps into the next level unless `entered` says it has already;
  /// the caller leaves it.
  template <class T>
  IMC_ALWAYS_INLINE bool leaf(Inline<T>& h, std::uint16_t id, const char* name, bool& entered) {
    std::unique_ptr<Message>& ptr = InlineAccess::ptr(h);
    if (IMC_UNLIKELY(id == null_message_id)) {
      ptr.reset();
      return true;
    }
    if (IMC_UNLIKELY(id != T::ID)) return r_.fail(Errc::bad_inline, name);
    if (!entered) {
      if (!r_.enter(name)) return false;
      entered = true;
    }
    if (!ptr) {
      // An Inline<T> holds a T or nothing. Made here, default-initialised as
      // T::create() makes it: the call to create() and the move of the handle
      // it returns made a TrexPlan's decode into a new message 10 % to 15 % slower.
      ptr.reset(new T);
      if constexpr (T::NESTS_MESSAGES) {
        // A new T that holds messages itself is read by its own decoder (a
        // direct call): in line, its lists' new elements made this decoder
        // slower, a TrexPlan's into a new message by 9%.
        r_.seek(p_);
        const bool ok = static_cast<T&>(*ptr).decode_fields(r_);
        p_ = r_.position();
        return ok;
      }
    }
    FieldDecoder<true, Swap> fields(r_, p_, end_);
    const bool ok = static_cast<T&>(*ptr).decode_with(fields);
    p_ = fields.p_;
    return ok;
  }

  /// The same for a list element held by value: the T that h holds is
  /// reused, or made in place, and read in line in either case (its lists'
  /// new elements are made in their own blocks, no heap block for each).
  template <class T>
  IMC_ALWAYS_INLINE bool leaf(InlineValue<T>& h, std::uint16_t id, const char* name,
                              bool& entered) {
    if (IMC_UNLIKELY(id == null_message_id)) {
      h.reset();
      return true;
    }
    if (IMC_UNLIKELY(id != T::ID)) return r_.fail(Errc::bad_inline, name);
    if (!entered) {
      if (!r_.enter(name)) return false;
      entered = true;
    }
    T& m = h ? *h : h.emplace();
    FieldDecoder<true, Swap> fields(r_, p_, end_);
    const bool ok = m.decode_with(fields);
    p_ = fields.p_;
    return ok;
  }

  template <bool, bool>
  friend class FieldDecoder;

  /// The decoder of a nested message read in line, at p (the cursor of the enclosing one).
  FieldDecoder(Reader& r, const std::uint8_t* p, const std::uint8_t* end) noexcept
      : r_(r), p_(p), end_(end) {}

  IMC_ALWAYS_INLINE std::size_t remaining() const noexcept {
    return static_cast<std::size_t>(end_ - p_);
  }

  template <class T>
  IMC_ALWAYS_INLINE void load_next(T& value) noexcept {
    load(p_, Swap, value);
    p_ += sizeof(T);
  }

  template <class T>
  IMC_ALWAYS_INLINE bool take(T& value, const char* where) noexcept {
    if (remaining() < sizeof(T)) return r_.fail(Errc::bad_payload, where);
    load_next(value);
    return true;
  }

  /// A plaintext or rawdata: its u16 length, then as many bytes.
  template <class Bytes>
  IMC_ALWAYS_INLINE bool sized(const char* name, Bytes& out) {
    std::uint16_t n = 0;
    if constexpr (Leaf && std::is_same_v<Bytes, std::string>) {
      if (IMC_LIKELY(remaining() >= 2 + 16)) {
        load_next(n);
        if (IMC_LIKELY(out.size() == n && n < 16 && holds_a_word(out))) {
          // As long as the string it replaces, with 16 bytes of payload
          // left: no other bounds check.
          overwrite_by_word(out, p_, n);
          p_ += n;
          return true;
        }
        if (IMC_LIKELY(n < 16 && holds_no_block(out))) {
          // A new string (in a new message), or one of another length with
          // no heap block to keep.
          remake_short(out, p_, n);
          p_ += n;
          return true;
        }
      } else if (!take(n, name)) {
        return false;
      }
    } else if (!take(n, name)) {
      return false;
    }
    if (remaining() < n) return r_.fail(Errc::bad_payload, name);
    if constexpr (std::is_same_v<Bytes, std::string>) {
      read_bytes(out, p_, n, end_);  // a leaf's other strings too: less code to compile
    } else if (Leaf && out.size() == n && n <= 16) {
      copy_short(out.data(), p_, n);
    } else {
      read_bytes(out, p_, n);
    }
    p_ += n;
    return true;
  }

  Reader& r_;
  const std::uint8_t* p_;    // the next field's first byte
  const std::uint8_t* end_;  // the payload's end
};

/// For messages of fixed size: one bounds check, then plain reads in the
/// host's byte order (or swapped, when Swap) through a local cursor (which
/// the compiler keeps in a register).
template <bool Swap>
struct DecodeFixedVisitor {
  const std::uint8_t* p;
  template <class T>
  IMC_ALWAYS_INLINE bool operator()(const char*, T& value) noexcept {
    load(p, Swap, value);
    p += sizeof(T);
    return true;
  }
};

/// Reads m in the host's byte order, or in the other one when Swap: a
/// message of fixed size is one bounds check and plain loads; one of
/// variable size lists its fields to a FieldDecoder.
template <bool Swap, class M>
bool decode_in_order(Reader& r, M& m) {
  if constexpr (M::IS_FIXED) {
    if (r.remaining() < M::MIN_SIZE) return r.fail(Errc::bad_payload, M::ABBREV.data());
    DecodeFixedVisitor<Swap> v{r.position()};
    M::for_each_field(m, v);
    r.skip(M::MIN_SIZE);
    return true;
  } else {
    FieldDecoder<false, Swap> d(r);
    return m.decode_with(d) && d.finish();
  }
}

/// The decoder of every message, in the packet's byte order.
template <class M>
bool decode_fields(Reader& r, M& m) {
  if (r.swaps()) return decode_in_order<true>(r, m);
  return decode_in_order<false>(r, m);
}

// --- visitors ---------------------------------------------------------------

/// Puts m (of the handle's type, or null) into a list element: the handle takes
/// it (a list element held by value: set_element in imc/message.hpp).
template <class H>
void set_element(H& h, std::unique_ptr<Message> m) noexcept {
  InlineAccess::ptr(h) = std::move(m);
}
/// A message-list of handles H (Inline<T>, InlineValue<T> or InlineOf<G>).
template <class H>
class VectorListRef final : public ListRef {
 public:
  explicit VectorListRef(std::vector<H>& v) : v_(v) {}
  std::size_t size() const noexcept override { return v_.size(); }
  Message* get(std::size_t i) const noexcept override { return v_[i].get(); }
  void resize(std::size_t n) override { v_.resize(n); }
  void set(std::size_t i, std::unique_ptr<Message> m) override { set_element(v_[i], std::move(m)); }
  bool allows(std::uint16_t id) const noexcept override { return H::allows(id); }

 private:
  std::vector<H>& v_;
};

struct DynamicVisitor {
  FieldVisitor& v;
  template <class T>
  bool operator()(const char* name, T& value) {
    if constexpr (std::is_enum_v<T>) {
      const auto before = static_cast<std::underlying_type_t<T>>(value);
      auto raw = before;
      const bool ok = v.field(name, raw);
      // Written back only when changed: a visitor that only reads may be
      // given a const message (see Message::visit_fields).
      if (raw != before) value = static_cast<T>(raw);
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
