// The table-driven codec of the library built with IMC_OPTIMIZE_FOR_SIZE (the
// CMake option of that name). Each message type then has, in its source, one
// constant table of its fields and a function that gives its members'
// addresses, and its payload_size, encode_fields, decode_fields and
// visit_fields are one call each into the walkers here (src/compact.cpp),
// which serve every type, both byte orders and every visitor. Same bytes and
// same errors as the compiled codecs of imc/codec.hpp; slower (a switch on
// each field's kind, a virtual call for each nested message), and far less
// code to compile. Included by the generated sources only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "imc/message.hpp"
#include "imc/wire.hpp"

namespace imc::detail::compact {

/// What a field is on the wire (an enumeration or bitfield is its integer).
enum class Kind : std::uint8_t {
  i8,
  u8,
  i16,
  u16,
  i32,
  u32,
  i64,
  f32,
  f64,
  text,     ///< plaintext: std::string
  bytes,    ///< rawdata: std::vector<std::uint8_t>
  message,  ///< an inline message: Inline<T> or InlineOf<G>, seen as its InlineBase
  list,     ///< a message-list: std::vector<H> of inline handles, or of InlineValue<T>
};

/// The operations on a message-list's vector that depend on its element type.
struct ListOps {
  std::size_t (*size)(const void* list) noexcept;
  /// The message at i < size(), or null.
  Message* (*get)(void* list, std::size_t i) noexcept;
  void (*resize)(void* list, std::size_t n);
  /// Reads the element at i < size() whose id (read already, and allowed) is
  /// `id` through the reader, one level deeper, reusing the message it holds;
  /// the null id empties it.
  bool (*decode)(Reader& r, void* list, std::size_t i, std::uint16_t id, const char* where);
  /// Puts a message (of an allowed type, or null) at i < size().
  void (*set)(void* list, std::size_t i, std::unique_ptr<Message> m);
};

/// ListOps for the vector type V (std::vector<Inline<T>>, of InlineOf<G> or
/// of InlineValue<T>).
template <class V>
struct ListOpsOf {
  using H = typename V::value_type;
  static V& list(void* v) noexcept { return *static_cast<V*>(v); }
  static std::size_t size(const void* v) noexcept { return static_cast<const V*>(v)->size(); }
  static Message* get(void* v, std::size_t i) noexcept { return list(v)[i].get(); }
  static void resize(void* v, std::size_t n) { list(v).resize(n); }
  static bool decode(Reader& r, void* v, std::size_t i, std::uint16_t id, const char* where) {
    H& h = list(v)[i];
    if constexpr (IsInlineValue<H>::value) {
      if (id == null_message_id) {
        h.reset();
        return true;
      }
      if (!r.enter(where)) return false;
      const bool ok = (h ? *h : h.emplace()).decode_fields(r);
      r.leave();
      return ok;
    } else {
      return decode_dynamic_inline(r, h, id, where);
    }
  }
  static void set(void* v, std::size_t i, std::unique_ptr<Message> m) {
    H& h = list(v)[i];
    if constexpr (IsInlineValue<H>::value) {
      set_element(h, std::move(m));
    } else {
      InlineRef{h, &H::allows}.set(std::move(m));
    }
  }
  static constexpr ListOps ops{&size, &get, &resize, &decode, &set};
};

/// Whether M is a message-list's vector (of any inline handle).
template <class M, class = void>
struct IsList : std::false_type {};
template <class M>
struct IsList<M, std::void_t<typename M::value_type>>
    : std::bool_constant<std::is_base_of_v<InlineBase, typename M::value_type> ||
                         IsInlineValue<typename M::value_type>::value> {};

/// One field of a message type, in wire order.
struct Field {
  const char* name;  ///< its wire name (abbrev), for errors and visitors
  Kind kind;
  /// An enum class or bitfield member: a visitor sees a copy of its integer,
  /// written back only when changed (a visitor that only reads may be given a
  /// const message).
  bool enumerated;
  /// The ids a message or list field allows (its handle type's allows).
  bool (*allows)(std::uint16_t id) noexcept;
  const ListOps* list;  ///< a list field's vector operations
};

/// The fields of one message type.
struct Table {
  const Field* fields;
  std::size_t count;
  /// Every field of fixed size: the payload is always MIN_SIZE bytes.
  bool fixed;
  std::size_t min_size;  ///< MIN_SIZE (the payload bytes of a message of fixed size)
  /// Puts the address of each member, in field order, into out[0 .. count):
  /// the scalar, the std::string, the byte vector, the InlineBase of an
  /// inline field, the vector of a list.
  void (*members)(Message& m, void** out) noexcept;
};

/// The field of wire name `name` whose member is of type M (decltype(T::member)).
template <class M>
constexpr Field field(const char* name) noexcept {
  if constexpr (std::is_enum_v<M>) {
    Field f = field<std::underlying_type_t<M>>(name);
    f.enumerated = true;
    return f;
  } else if constexpr (std::is_same_v<M, std::int8_t>) {
    return {name, Kind::i8, false, nullptr, nullptr};
  } else if constexpr (std::is_same_v<M, std::uint8_t>) {
    return {name, Kind::u8, false, nullptr, nullptr};
  } else if constexpr (std::is_same_v<M, std::int16_t>) {
    return {name, Kind::i16, false, nullptr, nullptr};
  } else if constexpr (std::is_same_v<M, std::uint16_t>) {
    return {name, Kind::u16, false, nullptr, nullptr};
  } else if constexpr (std::is_same_v<M, std::int32_t>) {
    return {name, Kind::i32, false, nullptr, nullptr};
  } else if constexpr (std::is_same_v<M, std::uint32_t>) {
    return {name, Kind::u32, false, nullptr, nullptr};
  } else if constexpr (std::is_same_v<M, std::int64_t>) {
    return {name, Kind::i64, false, nullptr, nullptr};
  } else if constexpr (std::is_same_v<M, float>) {
    return {name, Kind::f32, false, nullptr, nullptr};
  } else if constexpr (std::is_same_v<M, double>) {
    return {name, Kind::f64, false, nullptr, nullptr};
  } else if constexpr (std::is_same_v<M, std::string>) {
    return {name, Kind::text, false, nullptr, nullptr};
  } else if constexpr (std::is_same_v<M, std::vector<std::uint8_t>>) {
    return {name, Kind::bytes, false, nullptr, nullptr};
  } else if constexpr (std::is_base_of_v<InlineBase, M>) {
    return {name, Kind::message, false, &M::allows, nullptr};
  } else {
    static_assert(IsList<M>::value, "not a field's type");
    return {name, Kind::list, false, &M::value_type::allows, &ListOpsOf<M>::ops};
  }
}

/// A member's address as the walkers take it: an inline field's as its InlineBase.
template <class M>
void* at(M& member) noexcept {
  if constexpr (std::is_base_of_v<InlineBase, M>) {
    return static_cast<InlineBase*>(&member);
  } else {
    return &member;
  }
}

std::size_t payload_size(const Message& m, const Table& t) noexcept;
bool encode_fields(Writer& w, const Message& m, const Table& t) noexcept;
bool decode_fields(Reader& r, Message& m, const Table& t);
bool visit_fields(Message& m, FieldVisitor& v, const Table& t);

}  // namespace imc::detail::compact
