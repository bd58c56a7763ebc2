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
  bool operator()(const char*, const T& value) noexcept {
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
  bool operator()(const char* name, const T& value) noexcept {
    if constexpr (IsInline<T>::value) {
      return encode_inline(w, value, name);
    } else {
      w.put(value);
      return true;
    }
  }
  bool operator()(const char*, const std::string& v) noexcept {
    encode_text(w, v);
    return true;
  }
  bool operator()(const char*, const std::vector<std::uint8_t>& v) noexcept {
    encode_bytes(w, v);
    return true;
  }
  template <class H>
  bool operator()(const char* name, const std::vector<H>& list) noexcept {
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
  bool operator()(const char*, const T& value) noexcept {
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

bool decode_scalar(Reader& r, std::int8_t& v, const char* where) noexcept;
bool decode_scalar(Reader& r, std::uint8_t& v, const char* where) noexcept;
bool decode_scalar(Reader& r, std::int16_t& v, const char* where) noexcept;
bool decode_scalar(Reader& r, std::uint16_t& v, const char* where) noexcept;
bool decode_scalar(Reader& r, std::int32_t& v, const char* where) noexcept;
bool decode_scalar(Reader& r, std::uint32_t& v, const char* where) noexcept;
bool decode_scalar(Reader& r, std::int64_t& v, const char* where) noexcept;
bool decode_scalar(Reader& r, float& v, const char* where) noexcept;
bool decode_scalar(Reader& r, double& v, const char* where) noexcept;
bool decode_text(Reader& r, std::string& v, const char* where);
bool decode_bytes(Reader& r, std::vector<std::uint8_t>& v, const char* where);
/// Reads an inline message into h: a u16 id (0xFFFF: nothing), then its fields.
/// Reuses the message h already holds when it is of the same type.
bool decode_inline(Reader& r, InlineBase& h, bool (*allows)(std::uint16_t) noexcept,
                   const char* where);
/// Reads a message-list's count, refusing counts the payload can't hold
/// (every element takes at least its 2-byte id).
bool decode_count(Reader& r, std::uint16_t& count, const char* where) noexcept;

struct DecodeVisitor {
  Reader& r;
  template <class T>
  bool operator()(const char* name, T& value) {
    if constexpr (IsInline<T>::value) {
      return decode_inline(r, value, &T::allows, name);
    } else if constexpr (std::is_enum_v<T>) {
      std::underlying_type_t<T> raw{};
      const bool ok = decode_scalar(r, raw, name);
      value = static_cast<T>(raw);
      return ok;
    } else {
      return decode_scalar(r, value, name);
    }
  }
  bool operator()(const char* name, std::string& v) { return decode_text(r, v, name); }
  bool operator()(const char* name, std::vector<std::uint8_t>& v) {
    return decode_bytes(r, v, name);
  }
  template <class H>
  bool operator()(const char* name, std::vector<H>& list) {
    std::uint16_t count = 0;
    if (!decode_count(r, count, name)) return false;
    list.resize(count);
    for (H& h : list) {
      if (!decode_inline(r, h, &H::allows, name)) return false;
    }
    return true;
  }
};

/// For messages of fixed size: one bounds check, then plain reads through a
/// local cursor (which the compiler keeps in a register).
struct DecodeFixedVisitor {
  const std::uint8_t* p;
  bool swap;
  template <class T>
  bool operator()(const char*, T& value) noexcept {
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
    return M::for_each_field(m, DecodeVisitor{r});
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
