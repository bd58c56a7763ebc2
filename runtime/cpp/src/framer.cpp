// The framer of imc/framer.hpp: the same rules, byte for byte, as every
// backend's (conformance/README.md, "Streams").
#include "imc/framer.hpp"

#include <algorithm>
#include <istream>

#include "imc/crc16.hpp"
#include "imc/message.hpp"

namespace imc::framing {
namespace {

/// Bytes of a candidate needed to read its size field.
constexpr std::size_t size_end = 6;

std::uint16_t read_u16(const std::uint8_t* p, bool little) noexcept {
  return little ? static_cast<std::uint16_t>(p[0] | (p[1] << 8))
                : static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

}  // namespace

const char* skip_reason_name(SkipReason reason) noexcept {
  switch (reason) {
    case SkipReason::garbage:
      return "garbage";
    case SkipReason::bad_crc:
      return "bad_crc";
    case SkipReason::truncated:
      return "truncated";
  }
  return "garbage";
}

Framer::Framer(std::size_t max_packet)
    : max_(std::clamp<std::size_t>(max_packet, header_size + footer_size, max_packet_size)),
      lo_(static_cast<std::uint8_t>(sync_number & 0xFFu)),
      hi_(static_cast<std::uint8_t>(sync_number >> 8)) {}

void Framer::feed(const std::uint8_t* data, std::size_t size, std::vector<Event>& out) {
  fed_ += size;
  while (size > 0) {
    if (buf_.empty()) {
      // nothing held: scan the caller's bytes where they are, keep the tail
      const std::size_t used = scan(data, size, false, out);
      buf_.assign(data + used, data + size);
      base_ += used;
      return;
    }
    const std::size_t take = std::min(size, max_ - buf_.size());
    buf_.insert(buf_.end(), data, data + take);
    data += take;
    size -= take;
    std::vector<std::uint8_t> held;
    held.swap(buf_);
    const std::size_t used = scan(held.data(), held.size(), false, out);
    held.erase(held.begin(), held.begin() + static_cast<std::ptrdiff_t>(used));
    buf_.swap(held);
    base_ += used;
  }
}

void Framer::finish(std::vector<Event>& out) {
  std::vector<std::uint8_t> held;
  held.swap(buf_);
  base_ += scan(held.data(), held.size(), true, out);
  held.clear();
  buf_.swap(held);
  flush(out);
  claim_end_ = 0;
}

std::size_t Framer::scan(const std::uint8_t* v, std::size_t n, bool last, std::vector<Event>& out) {
  const std::uint64_t base = base_;
  std::size_t i = 0;
  while (i < n) {
    // the next sync at or after i
    std::size_t j = i;
    int order = 0;  // 1 little-endian, 2 big-endian
    for (; j + 1 < n; ++j) {
      if (v[j] == lo_ && v[j + 1] == hi_) {
        order = 1;
        break;
      }
      if (v[j] == hi_ && v[j + 1] == lo_) {
        order = 2;
        break;
      }
    }
    if (order == 0) {
      // no sync in v[i..]; the last byte may start one
      const std::size_t end = n - 1;
      if (v[end] == lo_ || v[end] == hi_) {
        skip(base + i, base + end, out);
        if (!last) return end;
        reject(base + end, SkipReason::truncated, base + n, out);
      } else {
        skip(base + i, base + n, out);
      }
      return n;
    }
    const bool little = order == 1;
    skip(base + i, base + j, out);
    const std::uint64_t at = base + j;
    const std::size_t avail = n - j;
    if (avail < size_end) {
      if (!last) return j;
      reject(at, SkipReason::truncated, base + n, out);
      i = j + 1;
      continue;
    }
    const std::size_t size = read_u16(v + j + 4, little);
    const std::size_t total = header_size + size + footer_size;
    if (total > max_) {
      skip(at, at + 1, out);
      i = j + 1;
      continue;
    }
    if (avail < total) {
      if (!last) return j;
      reject(at, SkipReason::truncated, base + n, out);
      i = j + 1;
      continue;
    }
    const std::size_t end = j + header_size + size;
    if (crc16(v + j, header_size + size) == read_u16(v + end, little)) {
      flush(out);
      Event e;
      e.kind = Event::Kind::packet;
      e.offset = at;
      e.length = total;
      e.data.assign(v + j, v + j + total);
      out.push_back(std::move(e));
      claim_end_ = 0;
      i = j + total;
    } else {
      reject(at, SkipReason::bad_crc, at + total, out);
      i = j + 1;
    }
  }
  return n;
}

void Framer::reject(std::uint64_t at, SkipReason reason, std::uint64_t end,
                    std::vector<Event>& out) {
  if (at < claim_end_) {
    claim_end_ = std::max(claim_end_, end);
  } else {
    claim_reason_ = reason;
    claim_end_ = end;
  }
  skip(at, at + 1, out);
}

void Framer::skip(std::uint64_t start, std::uint64_t stop, std::vector<Event>& out) {
  if (start < claim_end_) {
    const std::uint64_t cut = std::min(stop, claim_end_);
    add(start, cut, claim_reason_, out);
    start = cut;
  }
  if (start < stop) add(start, stop, SkipReason::garbage, out);
}

void Framer::add(std::uint64_t start, std::uint64_t stop, SkipReason reason,
                 std::vector<Event>& out) {
  if (start >= stop) return;
  if (pending_length_ > 0 && pending_reason_ == reason &&
      pending_start_ + pending_length_ == start) {
    pending_length_ += stop - start;
    return;
  }
  flush(out);
  pending_start_ = start;
  pending_length_ = stop - start;
  pending_reason_ = reason;
}

void Framer::flush(std::vector<Event>& out) {
  if (pending_length_ == 0) return;
  Event e;
  e.kind = Event::Kind::skipped;
  e.offset = pending_start_;
  e.length = pending_length_;
  e.reason = pending_reason_;
  out.push_back(std::move(e));
  pending_length_ = 0;
}

StreamReader::StreamReader(std::istream& in, std::size_t chunk, std::size_t max_packet)
    : in_(in), framer_(max_packet), chunk_(std::max<std::size_t>(chunk, 1)) {}

bool StreamReader::next(Event& event) {
  while (next_ == ready_.size()) {
    if (done_) return false;
    ready_.clear();
    next_ = 0;
    in_.read(chunk_.data(), static_cast<std::streamsize>(chunk_.size()));
    const std::streamsize got = in_.gcount();
    if (got > 0)
      framer_.feed(reinterpret_cast<const std::uint8_t*>(chunk_.data()),
                   static_cast<std::size_t>(got), ready_);
    if (!in_) {
      done_ = true;
      framer_.finish(ready_);
    }
  }
  event = std::move(ready_[next_++]);
  return true;
}

}  // namespace imc::framing
