// The walkers of the table-driven codec (imc/compact.hpp), compiled in the
// library built with IMC_OPTIMIZE_FOR_SIZE: one size, encode, decode and visit
// for every message type, both byte orders through a flag. Each follows the
// compiled codec of imc/codec.hpp check for check, so that a packet gives the
// same bytes and the same error kind either way.
#include "imc/compact.hpp"

#include <array>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace imc::detail::compact {

namespace {

/// The members' addresses of one message: on the stack for up to 64 fields
/// (the largest message of the LSTS specs has 27), on the heap beyond.
class Members {
 public:
  Members(Message& m, const Table& t) {
    if (t.count > local_.size()) {
      heap_.reset(new void*[t.count]);
      at_ = heap_.get();
    }
    if (t.count != 0) t.members(m, at_);
  }
  void* operator[](std::size_t i) const noexcept { return at_[i]; }

 private:
  std::array<void*, 64> local_;  // not zeroed: members() writes the first count
  std::unique_ptr<void*[]> heap_;
  void** at_ = local_.data();
};

/// The bytes of a field of fixed size (kinds i8 to f64), 0 for the others.
constexpr std::size_t fixed_size(Kind k) noexcept {
  switch (k) {
    case Kind::i8:
    case Kind::u8:
      return 1;
    case Kind::i16:
    case Kind::u16:
      return 2;
    case Kind::i32:
    case Kind::u32:
    case Kind::f32:
      return 4;
    case Kind::i64:
    case Kind::f64:
      return 8;
    default:
      return 0;
  }
}

/// Copies a scalar of N bytes between the member and the wire, swapping its
/// bytes when swap (the packet is not in the host's byte order).
template <std::size_t N>
void copy_swapped(std::uint8_t* to, const std::uint8_t* from, bool swap) noexcept {
  typename UintOfSize<N>::type bits;
  std::memcpy(&bits, from, N);
  if (swap) bits = byteswap(bits);
  std::memcpy(to, &bits, N);
}

/// The same for n = 1, 2, 4 or 8 (a field's fixed_size).
void copy_scalar(std::uint8_t* to, const std::uint8_t* from, std::size_t n, bool swap) noexcept {
  switch (n) {
    case 1:
      *to = *from;
      break;
    case 2:
      copy_swapped<2>(to, from, swap);
      break;
    case 4:
      copy_swapped<4>(to, from, swap);
      break;
    default:
      copy_swapped<8>(to, from, swap);
  }
}

const InlineBase& handle(void* member) noexcept {
  return *static_cast<const InlineBase*>(member);
}

/// An inline message's bytes: its id, then its fields (none when null).
std::size_t inline_size(const Message* m) noexcept {
  return 2 + (m != nullptr ? m->payload_size() : 0);
}

// --- encode -----------------------------------------------------------------

// An inline message: detail::encode_inline (imc/message.hpp), as the compiled
// codec's of a group or of any type.

template <class Bytes>
void encode_sized(Writer& w, const Bytes& v) noexcept {
  w.put(static_cast<std::uint16_t>(v.size()));
  w.put_bytes(v.data(), v.size());
}

// --- decode -----------------------------------------------------------------

/// Reads the fields of one message through a cursor of its own, which it
/// hands to the reader around nested messages, as FieldDecoder does.
class Decoder {
 public:
  explicit Decoder(Reader& r) noexcept : r_(r), p_(r.position()), end_(r.end()), swap_(r.swaps()) {}

  std::size_t remaining() const noexcept { return static_cast<std::size_t>(end_ - p_); }
  bool fail(Errc code, const char* where) noexcept { return r_.fail(code, where); }
  void finish() noexcept { r_.seek(p_); }

  /// Loads n bytes (a scalar the caller checked is there) into the member.
  void load(void* member, std::size_t n) noexcept {
    copy_scalar(static_cast<std::uint8_t*>(member), p_, n, swap_);
    p_ += n;
  }

  bool take(std::uint16_t& v, const char* where) noexcept {
    if (remaining() < sizeof v) return fail(Errc::bad_payload, where);
    load(&v, sizeof v);
    return true;
  }

  /// A plaintext or rawdata: its u16 length, then as many bytes.
  template <class Bytes>
  bool sized(Bytes& out, const char* where) {
    std::uint16_t n = 0;
    if (!take(n, where)) return false;
    if (remaining() < n) return fail(Errc::bad_payload, where);
    using Char = typename Bytes::value_type;
    if (out.size() == n) {
      copy_short(reinterpret_cast<std::uint8_t*>(out.data()), p_, n);  // a reused message's
    } else {
      out.assign(reinterpret_cast<const Char*>(p_), reinterpret_cast<const Char*>(p_ + n));
    }
    p_ += n;
    return true;
  }

  /// An inline message whose id, read already, is `id`, reusing the message
  /// the handle holds when it is of that type: through the reader (at this
  /// cursor), by detail::decode_dynamic_inline, as the compiled codec's of a
  /// group or of any type.
  bool inline_message(InlineBase& h, std::uint16_t id, bool (*allows)(std::uint16_t) noexcept,
                      const char* where) {
    if (id != null_message_id && !allows(id)) return fail(Errc::bad_inline, where);
    r_.seek(p_);
    const bool ok = decode_dynamic_inline(r_, h, id, where);
    p_ = r_.position();
    return ok;
  }

  bool message(InlineBase& h, const Field& f) {
    std::uint16_t id = 0;
    return take(id, f.name) && inline_message(h, id, f.allows, f.name);
  }

  bool list(void* v, const Field& f) {
    std::uint16_t count = 0;
    if (!take(count, f.name)) return false;
    // Every element takes at least its 2-byte id: a count the payload can't
    // hold is refused before any element is read.
    if (remaining() / 2 < count) return fail(Errc::bad_payload, f.name);
    f.list->resize(v, count);
    for (std::size_t i = 0; i < count; ++i) {
      std::uint16_t id = 0;
      if (!take(id, f.name)) return false;
      if (id != null_message_id && !f.allows(id)) return fail(Errc::bad_inline, f.name);
      r_.seek(p_);
      const bool ok = f.list->decode(r_, v, i, id, f.name);
      p_ = r_.position();
      if (!ok) return false;
    }
    return true;
  }

 private:
  Reader& r_;
  const std::uint8_t* p_;    // the next field's first byte
  const std::uint8_t* end_;  // the payload's end
  bool swap_;
};

// --- visit ------------------------------------------------------------------

/// A message-list seen through its ListOps.
class TableListRef final : public ListRef {
 public:
  TableListRef(void* list, const Field& f) noexcept : list_(list), f_(f) {}
  std::size_t size() const noexcept override { return f_.list->size(list_); }
  Message* get(std::size_t i) const noexcept override { return f_.list->get(list_, i); }
  void resize(std::size_t n) override { f_.list->resize(list_, n); }
  void set(std::size_t i, std::unique_ptr<Message> m) override {
    f_.list->set(list_, i, std::move(m));
  }
  bool allows(std::uint16_t id) const noexcept override { return f_.allows(id); }

 private:
  void* list_;
  const Field& f_;
};

/// Visits a scalar member of type T; an enumeration's through a copy of its
/// integer, written back only when the visitor changed it.
template <class T>
bool visit_scalar(FieldVisitor& v, const Field& f, void* member) {
  if (!f.enumerated) return v.field(f.name, *static_cast<T*>(member));
  T before{};
  std::memcpy(&before, member, sizeof before);
  T raw = before;
  const bool ok = v.field(f.name, raw);
  if (raw != before) std::memcpy(member, &raw, sizeof raw);
  return ok;
}

}  // namespace

std::size_t payload_size(const Message& m, const Table& t) noexcept {
  if (t.fixed) return t.min_size;
  const Members a(const_cast<Message&>(m), t);
  std::size_t n = 0;
  for (std::size_t i = 0; i < t.count; ++i) {
    const Field& f = t.fields[i];
    switch (f.kind) {
      case Kind::text:
        n += 2 + static_cast<const std::string*>(a[i])->size();
        break;
      case Kind::bytes:
        n += 2 + static_cast<const std::vector<std::uint8_t>*>(a[i])->size();
        break;
      case Kind::message:
        n += inline_size(handle(a[i]).get());
        break;
      case Kind::list: {
        n += 2;
        const std::size_t count = f.list->size(a[i]);
        for (std::size_t j = 0; j < count; ++j)
          n += inline_size(f.list->get(a[i], j));
        break;
      }
      default:
        n += fixed_size(f.kind);
    }
  }
  return n;
}

bool encode_fields(Writer& w, const Message& m, const Table& t) noexcept {
  const Members a(const_cast<Message&>(m), t);
  const bool swap = w.swaps();
  for (std::size_t i = 0; i < t.count; ++i) {
    const Field& f = t.fields[i];
    switch (f.kind) {
      case Kind::text:
        encode_sized(w, *static_cast<const std::string*>(a[i]));
        break;
      case Kind::bytes:
        encode_sized(w, *static_cast<const std::vector<std::uint8_t>*>(a[i]));
        break;
      case Kind::message:
        if (!encode_inline(w, handle(a[i]), f.name)) return false;
        break;
      case Kind::list: {
        const std::size_t count = f.list->size(a[i]);
        w.put(static_cast<std::uint16_t>(count));
        for (std::size_t j = 0; j < count; ++j) {
          if (!encode_inline(w, f.list->get(a[i], j), f.name)) return false;
        }
        break;
      }
      default: {
        const std::size_t n = fixed_size(f.kind);
        copy_scalar(w.position(), static_cast<const std::uint8_t*>(a[i]), n, swap);
        w.skip(n);
      }
    }
  }
  return true;
}

bool decode_fields(Reader& r, Message& m, const Table& t) {
  if (t.fixed && r.remaining() < t.min_size) {
    return r.fail(Errc::bad_payload, m.message_abbrev().data());
  }
  const Members a(m, t);
  Decoder d(r);
  for (std::size_t i = 0; i < t.count; ++i) {
    const Field& f = t.fields[i];
    switch (f.kind) {
      case Kind::text:
        if (!d.sized(*static_cast<std::string*>(a[i]), f.name)) return false;
        break;
      case Kind::bytes:
        if (!d.sized(*static_cast<std::vector<std::uint8_t>*>(a[i]), f.name)) return false;
        break;
      case Kind::message:
        if (!d.message(*static_cast<InlineBase*>(a[i]), f)) return false;
        break;
      case Kind::list:
        if (!d.list(a[i], f)) return false;
        break;
      default: {
        // A run of consecutive fields of fixed size: one bounds check for all
        // of them (named by the first), as FieldDecoder::fixed does.
        std::size_t end = i;
        std::size_t size = 0;
        while (end < t.count && fixed_size(t.fields[end].kind) != 0)
          size += fixed_size(t.fields[end++].kind);
        if (d.remaining() < size) return d.fail(Errc::bad_payload, f.name);
        for (; i < end; ++i)
          d.load(a[i], fixed_size(t.fields[i].kind));
        --i;
      }
    }
  }
  d.finish();
  return true;
}

bool visit_fields(Message& m, FieldVisitor& v, const Table& t) {
  const Members a(m, t);
  for (std::size_t i = 0; i < t.count; ++i) {
    const Field& f = t.fields[i];
    bool ok = true;
    switch (f.kind) {
      case Kind::i8:
        ok = visit_scalar<std::int8_t>(v, f, a[i]);
        break;
      case Kind::u8:
        ok = visit_scalar<std::uint8_t>(v, f, a[i]);
        break;
      case Kind::i16:
        ok = visit_scalar<std::int16_t>(v, f, a[i]);
        break;
      case Kind::u16:
        ok = visit_scalar<std::uint16_t>(v, f, a[i]);
        break;
      case Kind::i32:
        ok = visit_scalar<std::int32_t>(v, f, a[i]);
        break;
      case Kind::u32:
        ok = visit_scalar<std::uint32_t>(v, f, a[i]);
        break;
      case Kind::i64:
        ok = visit_scalar<std::int64_t>(v, f, a[i]);
        break;
      case Kind::f32:
        ok = v.field(f.name, *static_cast<float*>(a[i]));
        break;
      case Kind::f64:
        ok = v.field(f.name, *static_cast<double*>(a[i]));
        break;
      case Kind::text:
        ok = v.field(f.name, *static_cast<std::string*>(a[i]));
        break;
      case Kind::bytes:
        ok = v.field(f.name, *static_cast<std::vector<std::uint8_t>*>(a[i]));
        break;
      case Kind::message:
        ok = v.field(f.name, InlineRef{*static_cast<InlineBase*>(a[i]), f.allows});
        break;
      case Kind::list: {
        TableListRef ref(a[i], f);
        ok = v.field(f.name, ref);
        break;
      }
    }
    if (!ok) return false;
  }
  return true;
}

}  // namespace imc::detail::compact
