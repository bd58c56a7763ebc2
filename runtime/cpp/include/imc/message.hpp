// The message base class, inline message handles, field visitors and the packet API.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "imc/error.hpp"
#include "imc/sync.hpp"
#include "imc/wire.hpp"

namespace imc {

/// The nesting limit for inline messages, by default.
inline constexpr unsigned default_max_depth = 32;
/// Bytes before the payload and after it.
inline constexpr std::size_t header_size = 20;
inline constexpr std::size_t footer_size = 2;
/// The largest packet a 16-bit size field allows.
inline constexpr std::size_t max_packet_size = 65535;
/// The id an inline message field carries when it holds nothing.
inline constexpr std::uint16_t null_message_id = 0xFFFF;

/// The header values a packet carries besides the message (DUNE's defaults).
struct Header {
  double timestamp = -1.0;      ///< seconds since the epoch
  std::uint16_t src = 0xFFFF;   ///< source system address
  std::uint8_t src_ent = 0xFF;  ///< source entity
  std::uint16_t dst = 0xFFFF;   ///< destination system address
  std::uint8_t dst_ent = 0xFF;  ///< destination entity

  friend bool operator==(const Header& a, const Header& b) noexcept;
  friend bool operator!=(const Header& a, const Header& b) noexcept { return !(a == b); }
};

class FieldVisitor;

namespace detail {
/// A default Header (src/packet.cpp), which a new message's header is copied
/// from: one 16-byte copy, where its five members' initialisers are five
/// stores of their own widths (the compiler does not merge them across the
/// padding between them). Out of line, so that the compiler cannot split the
/// copy back into the members' stores.
extern const Header default_header;
}  // namespace detail

/// Every message type derives from Message. Its fields are plain public members.
class Message {
 public:
  virtual ~Message();

  /// Messages live on the heap through these: freed blocks are kept in a small
  /// per-thread cache (src/message_alloc.cpp) and handed to the next message
  /// of the same size, since decoding a message makes one per nested message.
  static void* operator new(std::size_t size);
  static void operator delete(void* block, std::size_t size) noexcept;

  Header header;
  /// Payload bytes left after the last field this spec knows (kept, re-emitted).
  std::vector<std::uint8_t> extra;

  virtual std::uint16_t message_id() const noexcept = 0;
  virtual std::string_view message_abbrev() const noexcept = 0;
  /// A deep copy of the same type. It goes through the wire form (one routine
  /// for every type, exact to the bit), so inline handles copy without each
  /// message type compiling a copy routine of its own.
  std::unique_ptr<Message> clone() const;

  /// Payload bytes of the fields, computed without encoding (extra not counted).
  virtual std::size_t payload_size() const noexcept = 0;

  /// Field-wise codec (no header, no extra): what an inline message is on the wire.
  virtual bool encode_fields(Writer& w) const noexcept = 0;
  virtual bool decode_fields(Reader& r) = 0;

  /// Visits every field in spec order with its wire name (JSON and other tools).
  /// One function serves readers and writers: a visitor that only reads may be
  /// given a const message through const_cast, as the JSON writer does.
  virtual bool visit_fields(FieldVisitor& v) = 0;

  /// Same type and same field values: the fields encode to the same bytes (so
  /// floats compare by their bits, and a NaN equals the same NaN).
  bool fields_equal(const Message& other) const;

  /// Same type, header, fields and extra bytes.
  friend bool operator==(const Message& a, const Message& b) {
    return a.header == b.header && a.extra == b.extra && a.fields_equal(b);
  }
  friend bool operator!=(const Message& a, const Message& b) { return !(a == b); }

 protected:
  // Inline: a new message is made on every decode.
  Message() noexcept : header(detail::default_header) {}
  // Out of line, so that every message type's copy does not inline them again.
  Message(const Message&);
  Message(Message&&) noexcept;
  Message& operator=(const Message&);
  Message& operator=(Message&&) noexcept;
};

namespace detail {
/// The bytes of freed message blocks the calling thread's cache holds (for tests).
std::size_t cached_message_bytes() noexcept;
/// A block of `size` bytes from that cache, and its return (the storage of
/// message-lists: see std::allocator<Inline<T>> below).
void* cached_block(std::size_t size);
void free_cached_block(void* block, std::size_t size) noexcept;
}  // namespace detail

/// A new default message of that id or abbrev, or null when the spec has none.
std::unique_ptr<Message> make_message(std::uint16_t id);
std::unique_ptr<Message> make_message(std::string_view abbrev);
/// The abbrev of a message id ("" if unknown), and the id of an abbrev (null_message_id).
std::string_view message_abbrev(std::uint16_t id) noexcept;
std::uint16_t message_id(std::string_view abbrev) noexcept;

namespace detail {
struct InlineAccess;
}

/// What all inline message handles share: they own one message or nothing.
class InlineBase {
 protected:
  /// A new M from args; with none, default-initialised, as M::create() makes
  /// it: every member has an initialiser, and make_unique<M>() would first
  /// zero the whole object.
  template <class M, class... Args>
  static std::unique_ptr<M> make_new(Args&&... args) {
    if constexpr (sizeof...(Args) == 0) {
      return std::unique_ptr<M>(new M);
    } else {
      return std::make_unique<M>(std::forward<Args>(args)...);
    }
  }

 public:
  Message* get() const noexcept { return ptr_.get(); }
  explicit operator bool() const noexcept { return ptr_ != nullptr; }
  void reset() noexcept { ptr_.reset(); }

  friend bool operator==(const InlineBase& a, const InlineBase& b) {
    if (!a.ptr_ || !b.ptr_) return !a.ptr_ && !b.ptr_;
    return a.ptr_->fields_equal(*b.ptr_);
  }
  friend bool operator!=(const InlineBase& a, const InlineBase& b) { return !(a == b); }

 protected:
  InlineBase() = default;
  ~InlineBase() = default;
  InlineBase(const InlineBase& other) : ptr_(other.ptr_ ? other.ptr_->clone() : nullptr) {}
  InlineBase(InlineBase&&) noexcept = default;
  InlineBase& operator=(const InlineBase& other) {
    if (this != &other) ptr_ = other.ptr_ ? other.ptr_->clone() : nullptr;
    return *this;
  }
  InlineBase& operator=(InlineBase&&) noexcept = default;

  std::unique_ptr<Message> ptr_;
  friend struct detail::InlineAccess;
};

/// An inline message field that holds one message type T, or nothing.
/// Only a T can be put in, which the compiler checks.
template <class T>
class Inline : public InlineBase {
 public:
  Inline() = default;
  Inline(std::nullptr_t) {}  // NOLINT: implicit on purpose
  Inline(T message) { ptr_ = std::make_unique<T>(std::move(message)); }  // NOLINT

  static constexpr bool allows(std::uint16_t id) noexcept { return id == T::ID; }

  T* get() const noexcept { return static_cast<T*>(ptr_.get()); }
  T& operator*() const noexcept { return *get(); }
  T* operator->() const noexcept { return get(); }

  template <class... Args>
  T& emplace(Args&&... args) {
    auto p = make_new<T>(std::forward<Args>(args)...);
    T& ref = *p;
    ptr_ = std::move(p);
    return ref;
  }
  Inline& operator=(T message) {
    emplace(std::move(message));
    return *this;
  }
  Inline& operator=(std::nullptr_t) noexcept {
    reset();
    return *this;
  }
};

/// A message-list's element of one message type T, or nothing, held by value:
/// the T is stored in the handle (in the list's own block), with no heap
/// block of its own and no virtual call to make, copy or destroy it. The
/// generated code holds a message-list's elements so (std::vector<InlineValue<T>>)
/// where its one type T cannot hold itself, and as Inline<T> where it can (a
/// T in a T's list would be infinitely large); an inline field is always an
/// Inline<T>. Its interface is Inline<T>'s, and what differs:
/// - the T moves with the handle: a message-list's elements move when the
///   vector grows (push_back, resize, insert), so a pointer or reference to an
///   element, or to anything in it, does not outlive that;
/// - it is a value: a const handle gives a const T, a copy copies the T (its
///   copy constructor, not Message::clone), and a move leaves the source
///   holding a moved-from T (reset() empties it).
template <class T>
class InlineValue {
 public:
  InlineValue() noexcept {}                             // NOLINT: the union's member stays unmade
  InlineValue(std::nullptr_t) noexcept {}               // NOLINT: implicit on purpose
  InlineValue(T message) { make(std::move(message)); }  // NOLINT: implicit on purpose
  InlineValue(const InlineValue& other) {
    if (other.full_) make(other.value_);
  }
  InlineValue(InlineValue&& other) noexcept {
    if (other.full_) make(std::move(other.value_));
  }
  InlineValue& operator=(const InlineValue& other) {
    if (this == &other) return *this;
    if (!other.full_) {
      reset();
    } else if (full_) {
      value_ = other.value_;
    } else {
      make(other.value_);
    }
    return *this;
  }
  InlineValue& operator=(InlineValue&& other) noexcept {
    if (this == &other) return *this;
    if (!other.full_) {
      reset();
    } else if (full_) {
      value_ = std::move(other.value_);
    } else {
      make(std::move(other.value_));
    }
    return *this;
  }
  ~InlineValue() { reset(); }

  static constexpr bool allows(std::uint16_t id) noexcept { return id == T::ID; }

  T* get() noexcept { return full_ ? &value_ : nullptr; }
  const T* get() const noexcept { return full_ ? &value_ : nullptr; }
  T& operator*() noexcept { return value_; }
  const T& operator*() const noexcept { return value_; }
  T* operator->() noexcept { return get(); }
  const T* operator->() const noexcept { return get(); }
  explicit operator bool() const noexcept { return full_; }
  void reset() noexcept {
    if (full_) {
      value_.~T();
      full_ = false;
    }
  }

  /// A new T from args (default-initialised with none), in place of the one it held.
  template <class... Args>
  T& emplace(Args&&... args) {
    if constexpr (sizeof...(Args) == 0) {
      reset();
      return make();
    } else {
      T made(std::forward<Args>(args)...);  // first: args may refer to the T held
      reset();
      return make(std::move(made));
    }
  }
  InlineValue& operator=(T message) {
    if (full_) {
      value_ = std::move(message);
    } else {
      make(std::move(message));
    }
    return *this;
  }
  InlineValue& operator=(std::nullptr_t) noexcept {
    reset();
    return *this;
  }

  friend bool operator==(const InlineValue& a, const InlineValue& b) {
    if (!a.full_ || !b.full_) return !a.full_ && !b.full_;
    return a.value_.fields_equal(b.value_);
  }
  friend bool operator!=(const InlineValue& a, const InlineValue& b) { return !(a == b); }

 private:
  /// Makes the T in place (it held none); with no args default-initialised, as
  /// `new T` is: every member has an initialiser, and T() would first zero
  /// the whole object.
  template <class... Args>
  T& make(Args&&... args) {
    if constexpr (sizeof...(Args) == 0) {
      ::new (static_cast<void*>(&value_)) T;
    } else {
      ::new (static_cast<void*>(&value_)) T(std::forward<Args>(args)...);
    }
    full_ = true;
    return value_;
  }

  union {
    T value_;
  };
  bool full_ = false;
};

namespace detail {
template <class H>
struct IsInlineValue : std::false_type {};
template <class T>
struct IsInlineValue<InlineValue<T>> : std::true_type {};
}  // namespace detail

/// The "message group" any message satisfies: a field of type message without a message-type.
struct AnyMessage {
  static constexpr std::string_view name = "Message";
  static constexpr bool allows(std::uint16_t) noexcept { return true; }
};

/// An inline message field that holds a message of group G (or any message,
/// G = AnyMessage), or nothing. Known types are checked at compile time,
/// messages of a dynamic type at run time.
template <class G>
class InlineOf : public InlineBase {
 public:
  InlineOf() = default;
  InlineOf(std::nullptr_t) {}  // NOLINT: implicit on purpose
  template <class M, class = std::enable_if_t<std::is_base_of_v<Message, M>>>
  InlineOf(M message) {  // NOLINT: implicit on purpose
    static_assert(G::allows(M::ID), "this field does not allow that message type");
    ptr_ = std::make_unique<M>(std::move(message));
  }

  static constexpr bool allows(std::uint16_t id) noexcept { return G::allows(id); }

  Message* get() const noexcept { return ptr_.get(); }
  Message& operator*() const noexcept { return *ptr_; }
  Message* operator->() const noexcept { return ptr_.get(); }
  /// The message as an M, or null when it holds nothing or another type.
  template <class M>
  M* get_if() const noexcept {
    return ptr_ && ptr_->message_id() == M::ID ? static_cast<M*>(ptr_.get()) : nullptr;
  }

  template <class M, class... Args>
  M& emplace(Args&&... args) {
    static_assert(G::allows(M::ID), "this field does not allow that message type");
    auto p = make_new<M>(std::forward<Args>(args)...);
    M& ref = *p;
    ptr_ = std::move(p);
    return ref;
  }
  /// Takes a message of a type known only at run time; false (and nothing
  /// changed) when the field does not allow it.
  bool set(std::unique_ptr<Message> message) noexcept {
    if (message && !G::allows(message->message_id())) return false;
    ptr_ = std::move(message);
    return true;
  }
  InlineOf& operator=(std::nullptr_t) noexcept {
    reset();
    return *this;
  }
};

using InlineAny = InlineOf<AnyMessage>;

namespace detail {
/// What std::allocator is for a vector of inline handles H: std::allocator's
/// interface, its blocks from the per-thread cache that messages come from.
template <class H>
struct ListAllocator {
  using value_type = H;
  using size_type = std::size_t;
  using difference_type = std::ptrdiff_t;
  using propagate_on_container_move_assignment = std::true_type;
  using is_always_equal = std::true_type;

  H* allocate(std::size_t n) {
    if (n > max_size()) throw std::bad_array_new_length();
    return static_cast<H*>(cached_block(n * sizeof(H)));
  }
  void deallocate(H* block, std::size_t n) noexcept { free_cached_block(block, n * sizeof(H)); }

  // std::allocator's members until C++20, which the library's
  // allocator_traits<std::allocator<T>> calls.
  std::size_t max_size() const noexcept { return static_cast<std::size_t>(-1) / sizeof(H); }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  void destroy(U* p) noexcept {
    p->~U();
  }

  // Every instance is equal. Hidden friends, found by argument-dependent
  // lookup through the base of both std::allocator specialisations below.
  friend bool operator==(const ListAllocator&, const ListAllocator&) noexcept { return true; }
  friend bool operator!=(const ListAllocator&, const ListAllocator&) noexcept { return false; }
};
}  // namespace detail

}  // namespace imc

/// The storage of a message-list (std::vector<imc::Inline<T>>, of
/// imc::InlineValue<T> or of imc::InlineOf<G>) comes from the per-thread cache of freed message
/// blocks (src/message_alloc.cpp), as the messages it holds do: decoding a TrexPlan into a new
/// message makes 11 lists of two sizes, more than the allocator's own cache keeps of one size. A
/// program-defined specialisation with std::allocator's members, all allocators equal
/// (ListAllocator's == and !=); the vector's type is unchanged. Each needs its own converting
/// constructor: C++17 cannot specialise std::allocator for every handle kind at once.
namespace std {
template <class T>
class allocator<imc::Inline<T>> : public imc::detail::ListAllocator<imc::Inline<T>> {
 public:
  allocator() noexcept = default;
  template <class U>
  allocator(const allocator<U>&) noexcept {}  // NOLINT: implicit, as std::allocator's
};
template <class T>
class allocator<imc::InlineValue<T>> : public imc::detail::ListAllocator<imc::InlineValue<T>> {
 public:
  allocator() noexcept = default;
  template <class U>
  allocator(const allocator<U>&) noexcept {}  // NOLINT: implicit, as std::allocator's
};
template <class G>
class allocator<imc::InlineOf<G>> : public imc::detail::ListAllocator<imc::InlineOf<G>> {
 public:
  allocator() noexcept = default;
  template <class U>
  allocator(const allocator<U>&) noexcept {}  // NOLINT: implicit, as std::allocator's
};
}  // namespace std

namespace imc {

/// A message-list field, type-erased for visitors: a vector of inline handles
/// (Inline<T>, InlineValue<T> or InlineOf<G>), whichever the list holds.
class ListRef {
 public:
  virtual std::size_t size() const noexcept = 0;
  /// The message at i < size(), or null. It is the list's own: a list that
  /// holds its elements by value (InlineValue<T>) moves them when it grows,
  /// so the pointer lasts until the list is resized.
  virtual Message* get(std::size_t i) const noexcept = 0;
  virtual void resize(std::size_t n) = 0;
  /// Puts a message (of an allowed type, or null) at i < size(); into a list
  /// that holds its elements by value, its fields are moved.
  virtual void set(std::size_t i, std::unique_ptr<Message> m) = 0;
  virtual bool allows(std::uint16_t id) const noexcept = 0;

 protected:
  ~ListRef() = default;
};

/// An inline message field, type-erased for visitors.
struct InlineRef {
  InlineBase& handle;
  bool (*allows)(std::uint16_t id) noexcept;
  void set(std::unique_ptr<Message> m) noexcept;
};

namespace detail {
// The codec of an inline message of a type known only at run time (a field of
// a group or of any type), through its virtual calls: one for both codecs
// (imc/codec.hpp, and imc/compact.hpp's table-driven one), in src/packet.cpp.

/// Makes `to` a copy of `from`, a message of the same type (header, fields
/// and extra bytes), through the wire form, as Message::clone does: one
/// routine for every type, where a list element held by value would
/// otherwise compile its type's copy in line.
void assign_by_wire(Message& to, const Message& from);

/// Puts m (of T, or null) into a list element held by value: the T it holds
/// (or a new one) is made a copy of m through the wire form (assign_by_wire:
/// a move or copy of T here would be T's whole copy compiled for each list
/// type, and this serves JSON and the reflection, not the codecs). A message
/// of another type, which the callers refuse first, empties it. One for both
/// codecs' list references (imc/codec.hpp, imc/compact.hpp).
template <class T>
void set_element(InlineValue<T>& h, std::unique_ptr<Message> m) {
  if (m == nullptr || m->message_id() != T::ID) {
    h.reset();
  } else {
    assign_by_wire(h ? *h : h.emplace(), *m);
  }
}

/// Writes its id (or the null id), then its fields one level deeper.
bool encode_inline(Writer& w, const InlineBase& h, const char* where) noexcept;
/// The same for the message m, or nothing (null): a list element of any handle.
bool encode_inline(Writer& w, const Message* m, const char* where) noexcept;
/// Reads the fields of message `id` (read already; not checked against the
/// field's types) one level deeper, reusing the message h holds when it is of
/// that type; the null id empties h.
bool decode_dynamic_inline(Reader& r, InlineBase& h, std::uint16_t id, const char* where);
}  // namespace detail

/// Sees every field of a message in spec order, with its wire name; returns
/// false to stop. Enumerations and bitfields are seen as their integer type.
class FieldVisitor {
 public:
  virtual bool field(const char* name, std::int8_t& v) = 0;
  virtual bool field(const char* name, std::uint8_t& v) = 0;
  virtual bool field(const char* name, std::int16_t& v) = 0;
  virtual bool field(const char* name, std::uint16_t& v) = 0;
  virtual bool field(const char* name, std::int32_t& v) = 0;
  virtual bool field(const char* name, std::uint32_t& v) = 0;
  virtual bool field(const char* name, std::int64_t& v) = 0;
  virtual bool field(const char* name, float& v) = 0;
  virtual bool field(const char* name, double& v) = 0;
  virtual bool field(const char* name, std::string& v) = 0;                ///< plaintext
  virtual bool field(const char* name, std::vector<std::uint8_t>& v) = 0;  ///< rawdata
  virtual bool field(const char* name, InlineRef v) = 0;
  virtual bool field(const char* name, ListRef& v) = 0;

 protected:
  ~FieldVisitor() = default;
};

/// Bitfields: enum classes that the spec declares as bitfields get |, &, ^, ~.
template <class E>
struct is_bitfield : std::false_type {};

template <class E, class = std::enable_if_t<is_bitfield<E>::value>>
constexpr E operator|(E a, E b) noexcept {
  using U = std::underlying_type_t<E>;
  return static_cast<E>(static_cast<U>(static_cast<U>(a) | static_cast<U>(b)));
}
template <class E, class = std::enable_if_t<is_bitfield<E>::value>>
constexpr E operator&(E a, E b) noexcept {
  using U = std::underlying_type_t<E>;
  return static_cast<E>(static_cast<U>(static_cast<U>(a) & static_cast<U>(b)));
}
template <class E, class = std::enable_if_t<is_bitfield<E>::value>>
constexpr E operator^(E a, E b) noexcept {
  using U = std::underlying_type_t<E>;
  return static_cast<E>(static_cast<U>(static_cast<U>(a) ^ static_cast<U>(b)));
}
template <class E, class = std::enable_if_t<is_bitfield<E>::value>>
constexpr E operator~(E a) noexcept {
  using U = std::underlying_type_t<E>;
  return static_cast<E>(static_cast<U>(~static_cast<U>(a)));
}
template <class E, class = std::enable_if_t<is_bitfield<E>::value>>
constexpr E& operator|=(E& a, E b) noexcept {
  return a = a | b;
}
template <class E, class = std::enable_if_t<is_bitfield<E>::value>>
constexpr E& operator&=(E& a, E b) noexcept {
  return a = a & b;
}
template <class E, class = std::enable_if_t<is_bitfield<E>::value>>
constexpr E& operator^=(E& a, E b) noexcept {
  return a = a ^ b;
}
/// True when any bit of `bits` is set in `value`.
template <class E, class = std::enable_if_t<is_bitfield<E>::value>>
constexpr bool any(E value, E bits = static_cast<E>(~std::underlying_type_t<E>{})) noexcept {
  return static_cast<std::underlying_type_t<E>>(value & bits) != 0;
}

/// How decode reads a packet.
struct DecodeOptions {
  /// Leftover payload bytes are an error (bad_payload) instead of `extra`.
  bool strict = false;
  /// Inline messages may nest this deep; deeper is too_deep.
  unsigned max_depth = default_max_depth;
};

/// Decodes one packet (header, payload, CRC) into a new message. Checks, in
/// this order: sync, length, CRC, message id, payload. Both byte orders.
Result<std::unique_ptr<Message>> decode(ByteView packet, const DecodeOptions& options = {});

/// Decodes one packet into an existing message of the packet's type, reusing
/// its storage (strings, lists, inline messages); unknown_message when the
/// packet holds another type.
Error decode(ByteView packet, Message& into, const DecodeOptions& options = {});

/// The bytes encode() writes for this message: header, payload, extra and CRC.
std::size_t packet_size(const Message& message) noexcept;

/// Encodes a packet in the given byte order (little-endian by default).
Result<std::vector<std::uint8_t>> encode(const Message& message,
                                         ByteOrder order = ByteOrder::little);

/// Encodes into `out` (resized to the packet), reusing its storage.
Error encode(const Message& message, std::vector<std::uint8_t>& out,
             ByteOrder order = ByteOrder::little);

}  // namespace imc
