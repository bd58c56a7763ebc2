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

inline bool encode_inline(Writer& w, const InlineBase& h, const char* where) noexcept {
  const Message* m = h.get();
  if (m == nullptr) {
    w.put(null_message_id);
    return true;
  }
  w.put(m->message_id());
  if (!w.enter(where)) return false;
  bool ok = m->encode_fields(w);
  w.leave();
  return ok;
}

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
  template <class Bytes>
  void put_bytes(const Bytes& v) noexcept {
    w.put(static_cast<std::uint16_t>(v.size()));
    w.put_bytes(v.data(), v.size());
  }
  bool operator()(const char*, const std::string& v) noexcept {
    put_bytes(v);
    return true;
  }
  bool operator()(const char*, const std::vector<std::uint8_t>& v) noexcept {
    put_bytes(v);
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

template <class M>
bool encode_fields(Writer& w, const M& m) noexcept {
  return M::for_each_field(m, EncodeVisitor{w});
}

// --- decode -----------------------------------------------------------------

/// Reads an inline message into h: a u16 id (0xFFFF: nothing), then its fields.
/// Reuses the message h already holds when it is of the same type.
template <class H>
bool decode_inline(Reader& r, H& h, const char* where) {
  std::uint16_t id = 0;
  if (!r.get(id, where)) return false;
  std::unique_ptr<Message>& ptr = InlineAccess::ptr(h);
  if (id == null_message_id) {
    ptr.reset();
    return true;
  }
  if (!H::allows(id)) return r.fail(Errc::bad_inline, where);
  if (!ptr || ptr->message_id() != id) {
    ptr = make_message(id);
    if (!ptr) return r.fail(Errc::bad_inline, where);
  }
  if (!r.enter(where)) return false;
  bool ok = ptr->decode_fields(r);
  r.leave();
  return ok;
}

struct DecodeVisitor {
  Reader& r;
  template <class T>
  bool operator()(const char* name, T& value) noexcept {
    return r.get(value, name);
  }
  bool operator()(const char* name, std::string& v) { return r.get_bytes(v, name); }
  bool operator()(const char* name, std::vector<std::uint8_t>& v) { return r.get_bytes(v, name); }
  template <class T>
  bool operator()(const char* name, Inline<T>& h) {
    return decode_inline(r, h, name);
  }
  template <class G>
  bool operator()(const char* name, InlineOf<G>& h) {
    return decode_inline(r, h, name);
  }
  template <class H>
  bool operator()(const char* name, std::vector<H>& list) {
    std::uint16_t count = 0;
    if (!r.get(count, name)) return false;
    // Every element takes at least its 2-byte id: refuse counts the payload can't hold.
    if (r.remaining() / 2 < count) return r.fail(Errc::bad_payload, name);
    list.resize(count);
    for (H& h : list) {
      if (!decode_inline(r, h, name)) return false;
    }
    return true;
  }
};

/// For messages of fixed size: one bounds check, then plain reads.
struct DecodeFixedVisitor {
  Reader& r;
  template <class T>
  bool operator()(const char*, T& value) noexcept {
    r.get_unchecked(value);
    return true;
  }
};

template <class M>
bool decode_fields(Reader& r, M& m) {
  if constexpr (M::IS_FIXED) {
    if (r.remaining() < M::MIN_SIZE) return r.fail(Errc::bad_payload, M::ABBREV);
    return M::for_each_field(m, DecodeFixedVisitor{r});
  } else {
    return M::for_each_field(m, DecodeVisitor{r});
  }
}

// --- equality ---------------------------------------------------------------

template <class T>
bool same(const T& a, const T& b) noexcept {
  if constexpr (std::is_floating_point_v<T>) {
    return std::memcmp(&a, &b, sizeof a) == 0;
  } else {
    return a == b;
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

template <class H>
class ConstVectorListRef final : public ListRef {
 public:
  explicit ConstVectorListRef(const std::vector<H>& v) : v_(v) {}
  std::size_t size() const noexcept override { return v_.size(); }
  const InlineBase& at(std::size_t i) const noexcept override { return v_[i]; }
  void resize(std::size_t) override {}
  void set(std::size_t, std::unique_ptr<Message>) override {}
  bool allows(std::uint16_t id) const noexcept override { return H::allows(id); }

 private:
  const std::vector<H>& v_;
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

struct ConstDynamicVisitor {
  ConstFieldVisitor& v;
  template <class T>
  bool operator()(const char* name, const T& value) {
    if constexpr (std::is_enum_v<T>) {
      return v.field(name, static_cast<std::underlying_type_t<T>>(value));
    } else if constexpr (IsInline<T>::value) {
      return v.field(name, static_cast<const InlineBase&>(value));
    } else {
      return v.field(name, value);
    }
  }
  template <class H>
  bool operator()(const char* name, const std::vector<H>& list) {
    ConstVectorListRef<H> ref(list);
    return v.field(name, static_cast<const ListRef&>(ref));
  }
  bool operator()(const char* name, const std::vector<std::uint8_t>& bytes) {
    return v.field(name, bytes);
  }
};

template <class M>
bool visit_fields(M& m, FieldVisitor& v) {
  return M::for_each_field(m, DynamicVisitor{v});
}
template <class M>
bool visit_fields(const M& m, ConstFieldVisitor& v) {
  return M::for_each_field(m, ConstDynamicVisitor{v});
}

}  // namespace imc::detail
