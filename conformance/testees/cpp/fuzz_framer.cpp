// libFuzzer target for the generated C++ framer, imc::framing::Framer (built by
// this directory's CMakeLists.txt with -DIMC_TESTEE_FUZZ=ON, clang only).
//
// The input's first byte picks a chunk size; the rest is a stream, framed as it
// is and with a good packet (made of the input's last bytes) spliced into its
// middle. Nothing may crash or trip the sanitizers, and:
// - the events tile the stream in order, each packet is the stream's bytes,
//   starts with the sync number, is as long as its size field says and has a
//   good CRC;
// - the framer never holds more than one 65535-byte packet;
// - feeding in chunks gives the events of feeding the whole stream at once;
// - the spliced packet is reported at its offset, unless a packet reported
//   over it (a false candidate whose CRC matched) took its bytes.
// A broken property aborts with a message, which libFuzzer reports as a crash.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "imc/imc.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;
using imc::framing::Event;

[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "imc-fuzz-framer: %s\n", what);
  std::abort();
}

std::vector<Event> frame(const Bytes& s, std::size_t chunk) {
  imc::framing::Framer framer;
  std::vector<Event> out;
  for (std::size_t at = 0; at < s.size(); at += chunk) {
    framer.feed(s.data() + at, std::min(chunk, s.size() - at), out);
    if (framer.buffered() > imc::max_packet_size) broken("holds more than one packet");
  }
  framer.finish(out);
  return out;
}

void check(const Bytes& s, std::size_t chunk) {
  const std::vector<Event> events = frame(s, chunk);
  std::uint64_t at = 0;
  for (const Event& e : events) {
    if (e.offset != at) broken("the events do not tile the stream");
    if (e.is_packet()) {
      const Bytes& p = e.data;
      if (p.size() != e.length || p.size() < 22 || e.offset + p.size() > s.size() ||
          !std::equal(p.begin(), p.end(), s.begin() + static_cast<std::ptrdiff_t>(e.offset)))
        broken("a packet is not the stream's bytes");
      std::uint16_t sync = 0;
      imc::detail::load(p.data(), false, sync);
      const bool swap = sync != imc::sync_number;
      if (swap && sync != imc::detail::byteswap(imc::sync_number)) broken("a packet's sync");
      std::uint16_t size = 0;
      std::uint16_t footer = 0;
      imc::detail::load(p.data() + 4, swap, size);
      if (std::size_t{size} + 22 != p.size()) broken("a packet's length is not its size field's");
      imc::detail::load(p.data() + 20 + size, swap, footer);
      if (imc::crc16(p.data(), 20u + size) != footer) broken("a packet with a bad CRC");
    }
    at += e.length;
  }
  if (at != s.size()) broken("the events do not cover the stream");
  if (!(frame(s, s.size() + 1) == events)) broken("chunking changes the events");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64u;
  const Bytes stream(data + 1, data + size);
  check(stream, chunk);

  // a good packet of the input's last (up to 40) bytes, in the byte order of
  // the first byte's top bit, spliced into the middle
  const std::size_t n = std::min<std::size_t>(stream.size(), 40);
  const bool swap = (data[0] & 0x80u) != 0;
  Bytes p(20, 0);
  imc::detail::store(p.data(), swap, imc::sync_number);
  imc::detail::store(p.data() + 4, swap, static_cast<std::uint16_t>(n));
  p.insert(p.end(), stream.end() - static_cast<std::ptrdiff_t>(n), stream.end());
  p.resize(p.size() + 2);
  imc::detail::store(p.data() + 20 + n, swap, imc::crc16(p.data(), 20 + n));
  Bytes spliced(stream.begin(), stream.begin() + static_cast<std::ptrdiff_t>(stream.size() / 2));
  const std::uint64_t at = spliced.size();
  spliced.insert(spliced.end(), p.begin(), p.end());
  spliced.insert(spliced.end(), stream.begin() + static_cast<std::ptrdiff_t>(stream.size() / 2),
                 stream.end());
  check(spliced, chunk);
  bool found = false;
  for (const Event& e : frame(spliced, chunk)) {
    if (!e.is_packet()) continue;
    if (e.offset == at && e.data == p) found = true;
    if (e.offset != at && e.offset < at + p.size() && at < e.offset + e.length) found = true;
  }
  if (!found) broken("the spliced packet was lost");
  return 0;
}
