// Borrowing views of packets: the runtime half of imc/views.hpp (generated),
// which has a view class per message. A view reads its fields where they lie
// in the packet's bytes, so reading one allocates nothing. imc::view::parse
// checks the packet once, as imc::decode does (sync, size, CRC, message id,
// then every length, count, inline id and the nesting), and reports the same
// error kinds; after that the accessors read without checks. A view borrows
// the bytes: they must outlive it. imc::view::walk is the one-pass way: it
// checks each field just before it hands it to a visitor, in one walk of the
// packet, without building a view (a SAX parser beside parse's DOM).
// Header-only: nothing of it is compiled into the library.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <memory>
#include <string_view>
#include <type_traits>

#include "imc/crc16.hpp"
#include "imc/error.hpp"
#include "imc/message.hpp"
#include "imc/sync.hpp"
#include "imc/wire.hpp"

namespace imc::view {

/// An inline message of a type known only at run time (a field of a group or
/// of any type): its id and where its fields lie. Null when the field holds
/// none. as<V>() is the view of that type (null when it is another one).
class Any {
 public:
  Any() = default;
  Any(std::uint16_t id, const std::uint8_t* p, bool swap) noexcept : id_(id), p_(p), swap_(swap) {}

  explicit operator bool() const noexcept { return p_ != nullptr; }
  /// The message id (null_message_id when null).
  std::uint16_t id() const noexcept { return p_ != nullptr ? id_ : null_message_id; }
  std::string_view abbrev() const noexcept { return imc::message_abbrev(id()); }
  /// The view of type V, or a null one when this holds another type or nothing.
  template <class V>
  V as() const noexcept {
    return p_ != nullptr && id_ == V::ID ? V(p_, swap_) : V();
  }
  /// The bytes of its fields.
  ByteView bytes() const noexcept;
  /// A new owning message of the same fields (nullptr when null).
  std::unique_ptr<Message> to_owned() const;

 private:
  std::uint16_t id_ = null_message_id;
  const std::uint8_t* p_ = nullptr;
  bool swap_ = false;
};

/// The events of walk() besides the fields' values: visit(name, Enter{id})
/// starts an inline message or list element of type id (its fields follow),
/// visit(name, Leave{id}) ends it; Null is an inline field or list element
/// holding none; ListBegin{size} and ListEnd{} enclose a message-list's
/// elements (whose events carry the list's name).
struct Enter {
  std::uint16_t id;
};
struct Leave {
  std::uint16_t id;
};
struct Null {};
struct ListBegin {
  std::size_t size;
};
struct ListEnd {};

/// What walk() gives for a packet it walked to its end: the header, the
/// message id, the payload bytes after the message's last field, and whether
/// the packet is not in the host's byte order.
struct Walked {
  Header header;
  std::uint16_t id = null_message_id;
  ByteView extra;
  bool swapped = false;
};

namespace detail {

template <bool Swap>
struct Walker;

// Defined in imc/views.hpp, by message id: the end of the fields of message
// `id` at p (checked already), and the check of them.
struct Check;
const std::uint8_t* skip_any(std::uint16_t id, const std::uint8_t* p, bool swap) noexcept;
const std::uint8_t* check_any(Check& c, std::uint16_t id, const std::uint8_t* p);
template <bool Swap, class Visit>
const std::uint8_t* walk_any(Walker<Swap>& w, std::uint16_t id, const std::uint8_t* p,
                             unsigned room, Visit& visit);

template <class T>
IMC_ALWAYS_INLINE T load(const std::uint8_t* p, bool swap) noexcept {
  T value{};
  imc::detail::load(p, swap, value);
  return value;
}

IMC_ALWAYS_INLINE std::uint16_t load_u16(const std::uint8_t* p, bool swap) noexcept {
  return load<std::uint16_t>(p, swap);
}

/// A plaintext's or rawdata's bytes at p (its length first).
IMC_ALWAYS_INLINE std::string_view text(const std::uint8_t* p, bool swap) noexcept {
  return {reinterpret_cast<const char*>(p + 2), load_u16(p, swap)};
}
IMC_ALWAYS_INLINE ByteView bytes(const std::uint8_t* p, bool swap) noexcept {
  return {p + 2, load_u16(p, swap)};
}

// --- the end of a field checked already ---------------------------------

IMC_ALWAYS_INLINE const std::uint8_t* after_sized(const std::uint8_t* p, bool swap) noexcept {
  return p + 2 + load_u16(p, swap);
}

template <class V>
IMC_ALWAYS_INLINE const std::uint8_t* after_inline(const std::uint8_t* p, bool swap) noexcept {
  const std::uint16_t id = load_u16(p, swap);
  return id == null_message_id ? p + 2 : V::skip_fields(p + 2, swap);
}

inline const std::uint8_t* after_inline_any(const std::uint8_t* p, bool swap) noexcept {
  const std::uint16_t id = load_u16(p, swap);
  return id == null_message_id ? p + 2 : skip_any(id, p + 2, swap);
}

template <class V>
inline const std::uint8_t* after_list(const std::uint8_t* p, bool swap) noexcept {
  std::uint16_t n = load_u16(p, swap);
  p += 2;
  for (; n != 0; --n)
    p = after_inline<V>(p, swap);
  return p;
}

inline const std::uint8_t* after_list_any(const std::uint8_t* p, bool swap) noexcept {
  std::uint16_t n = load_u16(p, swap);
  p += 2;
  for (; n != 0; --n)
    p = after_inline_any(p, swap);
  return p;
}

// --- the checks of parse -------------------------------------------------
//
// In imc::decode's order and with its error kinds. Each returns the end of
// what it checked, or nullptr (the error set) at the first failure; given
// nullptr it returns nullptr, so that a message's check is a chain.

struct Check {
  const std::uint8_t* end;
  bool swap;
  unsigned depth;  // of the message being checked: the top-level one is 1
  unsigned max_depth;
  Error error{};

  const std::uint8_t* fail(Errc code, const char* where) noexcept {
    error = Error(code, where);
    return nullptr;
  }
  std::size_t left(const std::uint8_t* p) const noexcept {
    return static_cast<std::size_t>(end - p);
  }

  /// n bytes of fixed-size fields.
  const std::uint8_t* fixed(const std::uint8_t* p, std::size_t n, const char* where) noexcept {
    if (p == nullptr) return nullptr;
    if (left(p) < n) return fail(Errc::bad_payload, where);
    return p + n;
  }
  /// A plaintext or rawdata.
  const std::uint8_t* sized(const std::uint8_t* p, const char* where) noexcept {
    if (p == nullptr) return nullptr;
    if (left(p) < 2) return fail(Errc::bad_payload, where);
    const std::size_t n = load_u16(p, swap);
    if (left(p) - 2 < n) return fail(Errc::bad_payload, where);
    return p + 2 + n;
  }
  /// The id of an inline message (into id).
  const std::uint8_t* id(const std::uint8_t* p, std::uint16_t& id, const char* where) noexcept {
    if (left(p) < 2) return fail(Errc::bad_payload, where);
    id = load_u16(p, swap);
    return p + 2;
  }
  /// The fields of an inline message one level deeper.
  template <class Fields>
  const std::uint8_t* nested(const std::uint8_t* p, const char* where, Fields&& fields) {
    if (depth >= max_depth) return fail(Errc::too_deep, where);
    ++depth;
    p = fields(p);
    --depth;
    return p;
  }
  /// An inline message of the one type V.
  template <class V>
  const std::uint8_t* inline_one(const std::uint8_t* p, const char* where) {
    if (p == nullptr) return nullptr;
    std::uint16_t i = 0;
    if ((p = id(p, i, where)) == nullptr || i == null_message_id) return p;
    if (i != V::ID) return fail(Errc::bad_inline, where);
    return nested(p, where, [this](const std::uint8_t* q) { return V::check_fields(*this, q); });
  }
  /// An inline message of any type `allows` takes.
  const std::uint8_t* inline_any(const std::uint8_t* p, bool (*allows)(std::uint16_t) noexcept,
                                 const char* where) {
    if (p == nullptr) return nullptr;
    std::uint16_t i = 0;
    if ((p = id(p, i, where)) == nullptr || i == null_message_id) return p;
    if (!allows(i) || imc::message_abbrev(i).empty()) return fail(Errc::bad_inline, where);
    return nested(p, where, [this, i](const std::uint8_t* q) { return check_any(*this, i, q); });
  }
  /// A message-list of V (an element's fields checked by element(p)).
  template <class Element>
  const std::uint8_t* list(const std::uint8_t* p, const char* where, Element&& element) {
    if (p == nullptr) return nullptr;
    if (left(p) < 2) return fail(Errc::bad_payload, where);
    std::uint16_t n = load_u16(p, swap);
    p += 2;
    // every element takes at least its 2-byte id
    if (left(p) / 2 < n) return fail(Errc::bad_payload, where);
    for (; n != 0 && p != nullptr; --n)
      p = element(p);
    return p;
  }
  template <class V>
  const std::uint8_t* list_one(const std::uint8_t* p, const char* where) {
    return list(p, where, [this, where](const std::uint8_t* q) { return inline_one<V>(q, where); });
  }
  const std::uint8_t* list_any(const std::uint8_t* p, bool (*allows)(std::uint16_t) noexcept,
                               const char* where) {
    return list(p, where, [this, allows, where](const std::uint8_t* q) {
      return inline_any(q, allows, where);
    });
  }
};

// --- the one-pass walk ---------------------------------------------------
//
// The checks of Check, each beside the load it guards, and the visit of what
// was checked. Swap (not the host's byte order) is a template argument, so
// that no length on the chain of loads waits for a test of the byte order.
// Each returns the end of what it walked, or nullptr (the error set) at the
// first failure, where the walk stops. A 2-byte prefix (a length, a count or
// an id) is loaded before its bounds check: the walk never goes past the
// payload's end (the invariant p <= end), and the packet holds its 2-byte CRC
// after it, so that load is within the packet even when the check fails.

template <bool Swap, class T>
IMC_ALWAYS_INLINE T get(const std::uint8_t* p) noexcept {
  T value{};
  imc::detail::load(p, Swap, value);
  return value;
}

// The nesting is not counted in the Walker but passed down by value as
// `room`, how many levels may still nest below the message being walked
// (max_depth less its depth, the top-level one's being 1): a count in memory
// would be stored and loaded around every nested message, and a visitor's
// own counters (which may alias it) with it.
template <bool Swap>
struct Walker {
  const std::uint8_t* end;
  Error error{};

  const std::uint8_t* fail(Errc code, const char* where) noexcept {
    error = Error(code, where);
    return nullptr;
  }
  /// Whether n bytes are left at p. Compared as addresses, p + n against the
  /// end, since p + n is where the walk goes next: one compare, no length
  /// left to compute first (and as integers, since p + n may lie past the
  /// packet's bytes when the check fails).
  IMC_ALWAYS_INLINE bool has(const std::uint8_t* p, std::size_t n) const noexcept {
    return IMC_LIKELY(reinterpret_cast<std::uintptr_t>(p) + n <=
                      reinterpret_cast<std::uintptr_t>(end));
  }
  /// A plaintext (as std::string_view) or rawdata (as ByteView).
  template <class As, class Visit>
  IMC_ALWAYS_INLINE const std::uint8_t* sized(const std::uint8_t* p, const char* where,
                                              Visit& visit) {
    const std::size_t n = get<Swap, std::uint16_t>(p);
    if (!has(p, 2 + n)) return fail(Errc::bad_payload, where);
    if constexpr (std::is_same_v<As, std::string_view>) {
      visit(where, std::string_view(reinterpret_cast<const char*>(p + 2), n));
    } else {
      visit(where, ByteView(p + 2, n));
    }
    return p + 2 + n;
  }
  /// An inline message of the one type V, or a list element of it.
  /// (Deep false: room is known not to be 0.)
  template <class V, bool Deep = true, class Visit>
  IMC_ALWAYS_INLINE const std::uint8_t* inline_one(const std::uint8_t* p, const char* where,
                                                   unsigned room, Visit& visit) {
    const std::uint16_t i = get<Swap, std::uint16_t>(p);
    if (!has(p, 2)) return fail(Errc::bad_payload, where);
    p += 2;
    if (IMC_UNLIKELY(i != V::ID)) {
      if (i != null_message_id) return fail(Errc::bad_inline, where);
      visit(where, Null{});
      return p;
    }
    if constexpr (Deep) {
      if (IMC_UNLIKELY(room == 0)) return fail(Errc::too_deep, where);
    }
    visit(where, Enter{V::ID});
    p = V::walk_fields(*this, p, room - 1, visit);
    if (IMC_UNLIKELY(p == nullptr)) return nullptr;
    visit(where, Leave{V::ID});
    return p;
  }
  /// An inline message of any type `allows` takes, or a list element of one.
  template <class Visit>
  const std::uint8_t* inline_any(const std::uint8_t* p, bool (*allows)(std::uint16_t) noexcept,
                                 const char* where, unsigned room, Visit& visit) {
    const std::uint16_t i = get<Swap, std::uint16_t>(p);
    if (!has(p, 2)) return fail(Errc::bad_payload, where);
    p += 2;
    if (i == null_message_id) {
      visit(where, Null{});
      return p;
    }
    if (!allows(i) || imc::message_abbrev(i).empty()) return fail(Errc::bad_inline, where);
    if (room == 0) return fail(Errc::too_deep, where);
    visit(where, Enter{i});
    p = walk_any(*this, i, p, room - 1, visit);
    if (p == nullptr) return nullptr;
    visit(where, Leave{i});
    return p;
  }
  /// A message-list's count, checked (at least its 2-byte id for every
  /// element, as Check::list); nullptr at an error.
  IMC_ALWAYS_INLINE const std::uint8_t* count(const std::uint8_t* p, std::uint16_t& n,
                                              const char* where) {
    n = get<Swap, std::uint16_t>(p);
    if (!has(p, 2 + 2 * std::size_t{n})) return fail(Errc::bad_payload, where);
    return p + 2;
  }
  /// A message-list of V (its elements walked in line, not through a call each).
  template <class V, class Visit>
  IMC_ALWAYS_INLINE const std::uint8_t* list_one(const std::uint8_t* p, const char* where,
                                                 unsigned room, Visit& visit) {
    std::uint16_t n = 0;
    if (IMC_UNLIKELY((p = count(p, n, where)) == nullptr)) return nullptr;
    visit(where, ListBegin{n});
    if (IMC_LIKELY(room != 0)) {
      // the nesting checked once for every element
      for (; n != 0; --n)
        if (IMC_UNLIKELY((p = inline_one<V, false>(p, where, room, visit)) == nullptr))
          return nullptr;
    } else {
      for (; n != 0; --n)
        if ((p = inline_one<V>(p, where, room, visit)) == nullptr) return nullptr;
    }
    visit(where, ListEnd{});
    return p;
  }
  /// A message-list of a group or of any type.
  template <class Visit>
  const std::uint8_t* list_any(const std::uint8_t* p, bool (*allows)(std::uint16_t) noexcept,
                               const char* where, unsigned room, Visit& visit) {
    std::uint16_t n = 0;
    if ((p = count(p, n, where)) == nullptr) return nullptr;
    visit(where, ListBegin{n});
    for (; n != 0; --n)
      if ((p = inline_any(p, allows, where, room, visit)) == nullptr) return nullptr;
    visit(where, ListEnd{});
    return p;
  }
};

/// A new owning message of type M from the fields at [p, end), checked already.
template <class M>
void read_owned(M& m, const std::uint8_t* p, const std::uint8_t* end, bool swap) {
  Reader r(p, end, swap, std::numeric_limits<unsigned>::max());
  m.decode_fields(r);
}

/// The element of a message-list of V whose id is at p (V: a view type, null
/// for a null element, or Any), and where the next element starts.
template <class V>
IMC_ALWAYS_INLINE V element(const std::uint8_t* p, bool swap) noexcept {
  return load_u16(p, swap) == null_message_id ? V() : V(p + 2, swap);
}
template <>
IMC_ALWAYS_INLINE Any element<Any>(const std::uint8_t* p, bool swap) noexcept {
  const std::uint16_t id = load_u16(p, swap);
  return id == null_message_id ? Any() : Any(id, p + 2, swap);
}
template <class V>
IMC_ALWAYS_INLINE const std::uint8_t* after_element(const std::uint8_t* p, bool swap) noexcept {
  if constexpr (std::is_same_v<V, Any>) {
    return after_inline_any(p, swap);
  } else {
    return after_inline<V>(p, swap);
  }
}

/// The field of a view at p: an inline message of the one type V, or null.
template <class V>
IMC_ALWAYS_INLINE V inline_one(const std::uint8_t* p, bool swap) noexcept {
  return load_u16(p, swap) == null_message_id ? V() : V(p + 2, swap);
}
IMC_ALWAYS_INLINE Any inline_any(const std::uint8_t* p, bool swap) noexcept {
  const std::uint16_t id = load_u16(p, swap);
  return id == null_message_id ? Any() : Any(id, p + 2, swap);
}

}  // namespace detail

/// A message-list in place: size(), and an input range of the elements' views
/// (V for a list of one type, whose null elements are null views; Any for a
/// list of a group or of any type).
template <class V>
class List {
 public:
  // It holds where the element starts, not its view, which it makes on
  // demand: a view kept in it went through memory, and reading a view just
  // stored stalls (a TrexPlan's walk took 2x as long).
  class iterator {
   public:
    using iterator_category = std::input_iterator_tag;
    using value_type = V;
    using difference_type = std::ptrdiff_t;
    using pointer = const V*;
    using reference = V;

    iterator() = default;
    iterator(const std::uint8_t* p, std::uint16_t left, bool swap) noexcept
        : p_(p), left_(left), swap_(swap) {}
    V operator*() const noexcept { return detail::element<V>(p_, swap_); }
    iterator& operator++() noexcept {
      p_ = detail::after_element<V>(p_, swap_);
      --left_;
      return *this;
    }
    void operator++(int) noexcept { ++*this; }
    friend bool operator==(const iterator& a, const iterator& b) noexcept {
      return a.left_ == b.left_;
    }
    friend bool operator!=(const iterator& a, const iterator& b) noexcept { return !(a == b); }

   private:
    const std::uint8_t* p_ = nullptr;
    std::uint16_t left_ = 0;
    bool swap_ = false;
  };

  List() = default;
  /// The list whose count is at p.
  List(const std::uint8_t* p, bool swap) noexcept
      : p_(p + 2), size_(detail::load_u16(p, swap)), swap_(swap) {}

  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  iterator begin() const noexcept { return iterator(p_, size_, swap_); }
  iterator end() const noexcept { return iterator(); }

 private:
  const std::uint8_t* p_ = nullptr;
  std::uint16_t size_ = 0;
  bool swap_ = false;
};

/// A packet, checked: its header, its message (Any; as<V>() for a type's
/// view) and the payload bytes after the message's last field.
class Packet {
 public:
  Header header;
  Any message;
  ByteView extra;
  bool swapped = false;  ///< not in the host's byte order

  /// The message's view of type V (null when the packet holds another type).
  template <class V>
  V as() const noexcept {
    return message.as<V>();
  }
  /// A new owning message, header and extra bytes included: what imc::decode
  /// gives for the same bytes.
  std::unique_ptr<Message> to_owned() const {
    std::unique_ptr<Message> m = message.to_owned();
    if (m) {
      m->header = header;
      m->extra.assign(extra.begin(), extra.end());
    }
    return m;
  }
};

namespace detail {

/// The packet's header checked as imc::decode does (sync, size, CRC, a known
/// message id); nullptr (and the error) when it fails.
struct Framed {
  const std::uint8_t* payload = nullptr;
  std::uint16_t id = null_message_id;
  std::uint16_t size = 0;
  bool swap = false;
  Header header;
};

// Always in line in walk(): out of line, its Framed went through memory and
// its call and Error result cost about 1.5 % of TrexPlan's walk.
IMC_ALWAYS_INLINE Error frame(ByteView packet, Framed& out) noexcept {
  const std::uint8_t* p = packet.data();
  if (packet.size() < 2) return Error(Errc::truncated, "shorter than the sync number");
  std::uint16_t sync = 0;
  std::memcpy(&sync, p, 2);
  if (sync == imc::sync_number) {
    out.swap = false;
  } else if (sync == imc::detail::byteswap(imc::sync_number)) {
    out.swap = true;
  } else {
    return Error(Errc::bad_sync, "not this spec's sync number");
  }
  if (packet.size() < header_size) return Error(Errc::truncated, "shorter than the header");
  const bool swap = out.swap;
  out.id = load_u16(p + 2, swap);
  out.size = load_u16(p + 4, swap);
  out.header.timestamp = load<double>(p + 6, swap);
  out.header.src = load_u16(p + 14, swap);
  out.header.src_ent = p[16];
  out.header.dst = load_u16(p + 17, swap);
  out.header.dst_ent = p[19];
  if (packet.size() < header_size + out.size + footer_size) {
    return Error(Errc::truncated, "shorter than the size in its header");
  }
  if (crc16(p, header_size + out.size) != load_u16(p + header_size + out.size, swap)) {
    return Error(Errc::bad_crc, "CRC-16 mismatch");
  }
  if (imc::message_abbrev(out.id).empty())
    return Error(Errc::unknown_message, "message id not in the spec");
  out.payload = p + header_size;
  return Error();
}

}  // namespace detail

/// Checks a packet as imc::decode does, the same errors in the same order,
/// and gives its view (which borrows packet's bytes).
inline Result<Packet> parse(ByteView packet, const DecodeOptions& options = {}) {
  detail::Framed f;
  const Error e = detail::frame(packet, f);
  if (e.code != Errc::ok) return e;
  detail::Check c{f.payload + f.size, f.swap, 1, options.max_depth};
  const std::uint8_t* last = detail::check_any(c, f.id, f.payload);
  if (last == nullptr) return c.error;
  if (last != c.end && options.strict)
    return Error(Errc::bad_payload, "bytes after the last field");
  Packet out;
  out.header = f.header;
  out.swapped = f.swap;
  out.message = Any(f.id, f.payload, f.swap);
  out.extra = ByteView(last, static_cast<std::size_t>(c.end - last));
  return out;
}

namespace detail {

template <bool Swap, class Visit>
Result<Walked> walk_framed(const Framed& f, Visit& visit, const DecodeOptions& options) {
  Walker<Swap> w{f.payload + f.size};
  const unsigned room = options.max_depth > 1 ? options.max_depth - 1 : 0;
  visit("", Enter{f.id});
  const std::uint8_t* last = walk_any(w, f.id, f.payload, room, visit);
  if (last == nullptr) return w.error;
  if (last != w.end && options.strict)
    return Error(Errc::bad_payload, "bytes after the last field");
  visit("", Leave{f.id});
  Walked out;
  out.header = f.header;
  out.id = f.id;
  out.extra = ByteView(last, static_cast<std::size_t>(w.end - last));
  out.swapped = Swap;
  return out;
}

}  // namespace detail

/// Checks `packet` as imc::decode does and calls visit(wire_name, value) for
/// each field in wire order, in one pass: each field is checked just before
/// it is visited, and no view is built (parse, then a view's accessors, walk
/// the packet twice). `value` is what the views' for_each_field passes for a
/// field of a number, enumeration, bitfield, plaintext (std::string_view) or
/// rawdata (ByteView); an inline message or a list element is Enter{id}, its
/// fields, Leave{id} (or Null{} when it holds none), and a message-list
/// ListBegin{size}, its elements, ListEnd{} (elements carry the list's name).
/// The walk starts with visit("", Enter{id}) and ends with visit("",
/// Leave{id}) for the packet's own message. visit returns nothing: the walk
/// does not stop early.
///
/// Errors: sync, size, CRC and a known message id are checked before the
/// first call. Then each field is checked just before it is visited (a run of
/// fixed-size fields as one), in the decoder's order and with its error kinds
/// (bad_payload, bad_inline, too_deep, and with options.strict bytes after the
/// last field, checked before the last Leave): the first failure ends the
/// walk with that error, and the visitor has then seen the fields before it
/// (and no Leave for the messages left open). So walk fails iff imc::decode
/// (and parse) fails, with the same error kind.
template <class Visit>
Result<Walked> walk(ByteView packet, Visit&& visit, const DecodeOptions& options = {}) {
  detail::Framed f;
  const Error e = detail::frame(packet, f);
  if (e.code != Errc::ok) return e;
  return f.swap ? detail::walk_framed<true>(f, visit, options)
                : detail::walk_framed<false>(f, visit, options);
}

inline ByteView Any::bytes() const noexcept {
  if (p_ == nullptr) return {};
  return {p_, static_cast<std::size_t>(detail::skip_any(id_, p_, swap_) - p_)};
}

inline std::unique_ptr<Message> Any::to_owned() const {
  if (p_ == nullptr) return nullptr;
  std::unique_ptr<Message> m = make_message(id_);
  if (m) {
    const ByteView b = bytes();
    Reader r(b.begin(), b.end(), swap_, std::numeric_limits<unsigned>::max());
    m->decode_fields(r);
  }
  return m;
}

}  // namespace imc::view
