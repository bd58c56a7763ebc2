// Packets: the header, the CRC, and the top-level decode and encode; and the
// inline messages of a type known only at run time, which both codecs share.
#include <cstring>
#include <limits>
#include <vector>

#include "imc/codec.hpp"
#include "imc/crc16.hpp"
#include "imc/message.hpp"

namespace imc {

std::string_view error_name(Errc code) noexcept {
  switch (code) {
    case Errc::ok:
      return "ok";
    case Errc::bad_sync:
      return "bad_sync";
    case Errc::truncated:
      return "truncated";
    case Errc::bad_crc:
      return "bad_crc";
    case Errc::unknown_message:
      return "unknown_message";
    case Errc::bad_payload:
      return "bad_payload";
    case Errc::bad_inline:
      return "bad_inline";
    case Errc::too_deep:
      return "too_deep";
    case Errc::out_of_range:
      return "out_of_range";
    case Errc::too_long:
      return "too_long";
    case Errc::bad_value:
      return "bad_value";
  }
  return "unknown";
}

bool operator==(const Header& a, const Header& b) noexcept {
  return std::memcmp(&a.timestamp, &b.timestamp, sizeof a.timestamp) == 0 && a.src == b.src &&
         a.src_ent == b.src_ent && a.dst == b.dst && a.dst_ent == b.dst_ent;
}

namespace {
/// The nesting limit of the in-memory round trips below: none.
constexpr unsigned unlimited = std::numeric_limits<unsigned>::max();
}  // namespace

const Header detail::default_header{};

Message::~Message() = default;
Message::Message(const Message&) = default;
Message::Message(Message&&) noexcept = default;
Message& Message::operator=(const Message&) = default;
Message& Message::operator=(Message&&) noexcept = default;

bool Message::fields_equal(const Message& other) const {
  if (this == &other) return true;
  if (message_id() != other.message_id()) return false;
  const std::size_t size = payload_size();
  if (size != other.payload_size()) return false;
  // Encoding is one-to-one, so equal bytes are equal fields.
  std::vector<std::uint8_t> a(size);
  std::vector<std::uint8_t> b(size);
  Writer wa(a.data(), a.data() + a.size(), false, unlimited);
  Writer wb(b.data(), b.data() + b.size(), false, unlimited);
  return encode_fields(wa) && other.encode_fields(wb) && a == b;
}

std::unique_ptr<Message> Message::clone() const {
  std::unique_ptr<Message> copy = make_message(message_id());
  if (copy) detail::assign_by_wire(*copy, *this);
  return copy;
}

void InlineRef::set(std::unique_ptr<Message> m) noexcept {
  detail::InlineAccess::ptr(handle) = std::move(m);
}

namespace detail {

void assign_by_wire(Message& to, const Message& from) {
  std::vector<std::uint8_t> bytes(from.payload_size());
  Writer w(bytes.data(), bytes.data() + bytes.size(), false, unlimited);
  Reader r(bytes.data(), bytes.data() + bytes.size(), false, unlimited);
  if (from.encode_fields(w)) to.decode_fields(r);
  to.header = from.header;
  to.extra = from.extra;
}

bool encode_inline(Writer& w, const InlineBase& h, const char* where) noexcept {
  return encode_inline(w, h.get(), where);
}

namespace {
/// A message or null seen as an inline handle, for encode_nested.
struct Held {
  const Message* m;
  const Message* get() const noexcept { return m; }
};
}  // namespace

bool encode_inline(Writer& w, const Message* m, const char* where) noexcept {
  return encode_nested(w, Held{m}, where);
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
  return decode_nested(r, *ptr, where);
}

}  // namespace detail

namespace {

/// What the header says, once sync, length and CRC are checked.
struct Frame {
  std::uint16_t id = 0;
  Header header;
  const std::uint8_t* payload = nullptr;
  std::size_t size = 0;
  bool swap = false;
};

Error read_frame(ByteView packet, Frame& f) noexcept {
  const std::uint8_t* p = packet.data();
  if (packet.size() < 2) return {Errc::truncated, "shorter than the sync number"};
  std::uint16_t sync;
  std::memcpy(&sync, p, 2);
  if (sync == sync_number) {
    f.swap = false;
  } else if (sync == detail::byteswap(sync_number)) {
    f.swap = true;
  } else {
    return {Errc::bad_sync, "not this spec's sync number"};
  }
  if (packet.size() < header_size) return {Errc::truncated, "shorter than the header"};
  Reader r(p + 2, p + header_size, f.swap, 0);
  std::uint16_t size = 0;
  r.get_unchecked(f.id);
  r.get_unchecked(size);
  r.get_unchecked(f.header.timestamp);
  r.get_unchecked(f.header.src);
  r.get_unchecked(f.header.src_ent);
  r.get_unchecked(f.header.dst);
  r.get_unchecked(f.header.dst_ent);
  if (packet.size() < header_size + size + footer_size) {
    return {Errc::truncated, "shorter than the size in its header"};
  }
  std::uint16_t crc;
  std::memcpy(&crc, p + header_size + size, 2);
  if (f.swap) crc = detail::byteswap(crc);
  if (crc16(p, header_size + size) != crc) return {Errc::bad_crc, "CRC-16 mismatch"};
  f.payload = p + header_size;
  f.size = size;
  return {};
}

Error read_payload(const Frame& f, Message& m, const DecodeOptions& options) {
  Reader r(f.payload, f.payload + f.size, f.swap, options.max_depth);
  if (!m.decode_fields(r)) return r.error();
  const std::size_t left = r.remaining();
  if (left != 0 && options.strict) return {Errc::bad_payload, "bytes after the last field"};
  if (left == 0) {
    m.extra.clear();  // what a new message has already: no call to assign
  } else {
    m.extra.assign(r.position(), r.position() + left);
  }
  m.header = f.header;
  return {};
}

}  // namespace

Result<std::unique_ptr<Message>> decode(ByteView packet, const DecodeOptions& options) {
  Frame f;
  if (Error e = read_frame(packet, f)) return e;
  std::unique_ptr<Message> m = make_message(f.id);
  if (!m) return Error(Errc::unknown_message, "message id not in the spec");
  if (Error e = read_payload(f, *m, options)) return e;
  return m;
}

Error decode(ByteView packet, Message& into, const DecodeOptions& options) {
  Frame f;
  if (Error e = read_frame(packet, f)) return e;
  if (f.id != into.message_id()) {
    return {Errc::unknown_message, make_message(f.id) ? "the packet holds another message type"
                                                      : "message id not in the spec"};
  }
  return read_payload(f, into, options);
}

std::size_t packet_size(const Message& message) noexcept {
  return header_size + message.payload_size() + message.extra.size() + footer_size;
}

Error encode(const Message& message, std::vector<std::uint8_t>& out, ByteOrder order) {
  const std::size_t total = packet_size(message);
  if (total > max_packet_size) return {Errc::too_long, "packet over 65535 bytes"};
  out.resize(total);
  const std::size_t payload = total - header_size - footer_size;
  Writer w(out.data(), out.data() + total, order != host_byte_order(), default_max_depth);
  const Header& h = message.header;
  w.put(sync_number);
  w.put(message.message_id());
  w.put(static_cast<std::uint16_t>(payload));
  w.put(h.timestamp);
  w.put(h.src);
  w.put(h.src_ent);
  w.put(h.dst);
  w.put(h.dst_ent);
  if (!message.encode_fields(w)) return w.error();
  w.put_bytes(message.extra.data(), message.extra.size());
  w.put(crc16(out.data(), total - footer_size));
  return {};
}

Result<std::vector<std::uint8_t>> encode(const Message& message, ByteOrder order) {
  std::vector<std::uint8_t> out;
  if (Error e = encode(message, out, order)) return e;
  return out;
}

}  // namespace imc
