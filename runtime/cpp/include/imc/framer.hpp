// Packets out of a byte stream. A Framer is fed bytes in chunks of any size
// (one byte at a time included) and reports, in stream order, each packet it
// finds (its stream offset and bytes, header to CRC, for imc::decode) and each
// range of bytes it skipped, with the reason. StreamReader does the same over
// a std::istream.
//
// It resynchronises as DUNE does: it looks for imc::sync_number in either byte
// order, reads the size field, checks the CRC-16, and on any failure moves ONE
// byte on, so a good packet after garbage, a bad CRC or a packet cut short is
// never lost. The rules, which every backend's framer follows:
//
// - A candidate starts where two bytes are the sync number in either byte
//   order. Its size field gives the packet length 20 + size + 2; a candidate
//   longer than the framer's maximum is no packet (its first byte is skipped).
//   One whose CRC matches is a packet, and the scan goes on after it; one whose
//   CRC does not is rejected (bad_crc), and the scan goes on at its second
//   byte. At the end of the stream a candidate without all its bytes (even a
//   lone last byte that starts a sync) is rejected (truncated).
// - A rejected candidate claims its extent (to its announced end; for
//   truncated to the end of the stream): a skipped byte inside a claim has the
//   claim's reason, any other is garbage. A candidate rejected inside a claim
//   extends it and keeps its reason; a packet ends the claim.
// - Adjacent skipped bytes of one reason are one range, reported when it is
//   complete, so the events do not depend on how the stream was cut.
//
// The framer holds at most one maximum-size packet of bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <vector>

namespace imc::framing {

/// Why the framer skipped a range of bytes.
enum class SkipReason : std::uint8_t {
  garbage,    ///< no packet starts there
  bad_crc,    ///< a candidate (and what it announced) whose CRC-16 did not match
  truncated,  ///< a candidate the stream ended inside
};

/// "garbage", "bad_crc" or "truncated".
const char* skip_reason_name(SkipReason reason) noexcept;

/// What the framer found in the stream: a packet or a skipped range.
struct Event {
  enum class Kind : std::uint8_t { packet, skipped };
  Kind kind = Kind::skipped;
  std::uint64_t offset = 0;                 ///< stream offset of the first byte
  std::uint64_t length = 0;                 ///< bytes of the stream it covers
  SkipReason reason = SkipReason::garbage;  ///< for a skipped range
  std::vector<std::uint8_t> data;           ///< for a packet: the whole packet

  bool is_packet() const noexcept { return kind == Kind::packet; }
  friend bool operator==(const Event& a, const Event& b) noexcept {
    return a.kind == b.kind && a.offset == b.offset && a.length == b.length &&
           (a.kind == Kind::packet ? a.data == b.data : a.reason == b.reason);
  }
  friend bool operator!=(const Event& a, const Event& b) noexcept { return !(a == b); }
};

/// Finds packets in a byte stream fed in chunks of any size; see above.
class Framer {
 public:
  /// A framer for packets of up to max_packet bytes (clamped to 22..65535): a
  /// longer candidate is garbage.
  explicit Framer(std::size_t max_packet = 65535);

  /// Feeds size bytes; appends the events they complete to out, in order.
  void feed(const std::uint8_t* data, std::size_t size, std::vector<Event>& out);
  /// Ends the stream: what is held is scanned once more (a candidate without
  /// all its bytes is truncated), the events are appended to out. The framer
  /// is then empty; a further feed goes on at the same offset.
  void finish(std::vector<Event>& out);

  /// Bytes fed so far: the stream offset of the next byte fed.
  std::uint64_t offset() const noexcept { return fed_; }
  /// Bytes held, not decided yet (at most the maximum packet size).
  std::size_t buffered() const noexcept { return buf_.size(); }

 private:
  std::size_t scan(const std::uint8_t* v, std::size_t n, bool last, std::vector<Event>& out);
  void reject(std::uint64_t at, SkipReason reason, std::uint64_t end, std::vector<Event>& out);
  void skip(std::uint64_t start, std::uint64_t stop, std::vector<Event>& out);
  void add(std::uint64_t start, std::uint64_t stop, SkipReason reason, std::vector<Event>& out);
  void flush(std::vector<Event>& out);

  std::size_t max_;
  std::uint8_t lo_;
  std::uint8_t hi_;
  std::vector<std::uint8_t> buf_;  // bytes not decided yet
  std::uint64_t base_ = 0;         // stream offset of buf_[0]
  std::uint64_t fed_ = 0;
  std::uint64_t claim_end_ = 0;
  SkipReason claim_reason_ = SkipReason::garbage;
  std::uint64_t pending_start_ = 0;  // the skipped range not reported yet
  std::uint64_t pending_length_ = 0;
  SkipReason pending_reason_ = SkipReason::garbage;
};

/// The events of a std::istream, read chunk bytes at a time; the end of the
/// stream (or a read error) is the end of the stream.
class StreamReader {
 public:
  explicit StreamReader(std::istream& in, std::size_t chunk = 65536,
                        std::size_t max_packet = 65535);
  /// The next event into event; false when there is none left.
  bool next(Event& event);
  const Framer& framer() const noexcept { return framer_; }

 private:
  std::istream& in_;
  Framer framer_;
  std::vector<char> chunk_;
  std::vector<Event> ready_;
  std::size_t next_ = 0;
  bool done_ = false;
};

}  // namespace imc::framing
