// Property and hostile-input checks of imc::framing::Framer, built and run by
// tests/test_framer.py against the generated C++ project of spec/IMC.xml.
//
// Property: packets (either byte order, random payloads) with random garbage
// spliced in between (random bytes, lone and paired sync bytes), fed in random
// chunk sizes: every packet is reported at its offset (or lies under another
// reported packet, which only a false candidate with a matching CRC makes),
// every reported packet has a good CRC, the events tile the stream, and the
// events do not depend on the chunking. Hostile: a log of zeros, random
// garbage, a run of sync numbers, one 65535-byte packet fed a byte at a time,
// a stream read through StreamReader: bounded buffer, nothing valid lost.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <imc/imc.hpp>

namespace {

using Bytes = std::vector<std::uint8_t>;
using imc::framing::Event;
using imc::framing::Framer;

int failures = 0;

void fail(const char* what, std::uint64_t at) {
  std::printf("FAIL: %s (at %llu)\n", what, static_cast<unsigned long long>(at));
  ++failures;
}

void put_u16(Bytes& out, std::uint16_t v, bool little) {
  if (little) {
    out.push_back(static_cast<std::uint8_t>(v & 0xFFu));
    out.push_back(static_cast<std::uint8_t>(v >> 8));
  } else {
    out.push_back(static_cast<std::uint8_t>(v >> 8));
    out.push_back(static_cast<std::uint8_t>(v & 0xFFu));
  }
}

Bytes packet(const Bytes& payload, bool little) {
  Bytes p;
  put_u16(p, imc::sync_number, little);
  put_u16(p, 7, little);
  put_u16(p, static_cast<std::uint16_t>(payload.size()), little);
  p.resize(20, 0);
  p.insert(p.end(), payload.begin(), payload.end());
  put_u16(p, imc::crc16(p.data(), p.size()), little);
  return p;
}

bool good_crc(const Bytes& p) {
  if (p.size() < 22) return false;
  const bool little = p[0] == (imc::sync_number & 0xFFu);
  const std::size_t n = p.size() - 2;
  const std::uint16_t footer = little ? static_cast<std::uint16_t>(p[n] | (p[n + 1] << 8))
                                      : static_cast<std::uint16_t>((p[n] << 8) | p[n + 1]);
  return imc::crc16(p.data(), n) == footer;
}

std::vector<Event> frame(const Bytes& s, std::size_t chunk, std::size_t* max_buffered = nullptr) {
  Framer f;
  std::vector<Event> out;
  for (std::size_t at = 0; at < s.size(); at += chunk) {
    f.feed(s.data() + at, std::min(chunk, s.size() - at), out);
    if (max_buffered != nullptr && f.buffered() > *max_buffered) *max_buffered = f.buffered();
  }
  f.finish(out);
  return out;
}

/// The events cover the stream in order; packets are the stream's bytes, good CRC.
void check_tiles(const Bytes& s, const std::vector<Event>& events) {
  std::uint64_t at = 0;
  for (const Event& e : events) {
    if (e.offset != at) fail("events do not tile the stream", e.offset);
    if (e.is_packet()) {
      if (e.data.size() != e.length || e.offset + e.length > s.size() ||
          !std::equal(e.data.begin(), e.data.end(), s.begin() + static_cast<long>(e.offset)))
        fail("a packet is not the stream's bytes", e.offset);
      if (!good_crc(e.data)) fail("a packet with a bad CRC", e.offset);
    }
    at += e.length;
  }
  if (at != s.size()) fail("events do not cover the stream", at);
}

void property(std::mt19937_64& rng, int rounds) {
  for (int round = 0; round < rounds; ++round) {
    Bytes s;
    std::vector<std::pair<std::uint64_t, Bytes>> placed;
    const int count = 1 + static_cast<int>(rng() % 8);
    for (int k = 0; k <= count; ++k) {
      const std::size_t garbage = rng() % 40;
      for (std::size_t g = 0; g < garbage; ++g) {
        const unsigned pick = static_cast<unsigned>(rng() % 10);
        s.push_back(pick == 0   ? std::uint8_t{0x54}
                    : pick == 1 ? std::uint8_t{0xFE}
                                : static_cast<std::uint8_t>(rng()));
      }
      if (k == count) break;
      Bytes payload(rng() % 60);
      for (auto& b : payload)
        b = static_cast<std::uint8_t>(rng());
      Bytes p = packet(payload, (rng() & 1u) != 0);
      placed.emplace_back(s.size(), p);
      s.insert(s.end(), p.begin(), p.end());
    }
    const std::size_t chunk = 1 + rng() % 50;
    std::size_t buffered = 0;
    const auto events = frame(s, chunk, &buffered);
    check_tiles(s, events);
    if (!(events == frame(s, s.size() + 1))) fail("chunking changes the events", chunk);
    if (buffered > 65535) fail("buffer over one packet", buffered);
    for (const auto& [at, p] : placed) {
      bool found = false;
      for (const Event& e : events) {
        if (!e.is_packet()) continue;
        if (e.offset == at && e.data == p) found = true;
        // lost only under a packet found over it (a false candidate's CRC matched)
        if (e.offset < at + p.size() && at < e.offset + e.length && e.offset != at) found = true;
      }
      if (!found) fail("a valid packet was lost", at);
    }
  }
}

void hostile(std::mt19937_64& rng) {
  // a log of zeros: one garbage range, nothing held
  Bytes zeros(1 << 20, 0);
  std::size_t buffered = 0;
  auto events = frame(zeros, 4096, &buffered);
  if (events.size() != 1 || events[0].is_packet() || events[0].length != zeros.size() ||
      events[0].reason != imc::framing::SkipReason::garbage)
    fail("zeros are not one garbage range", 0);
  if (buffered > 1) fail("zeros are held", buffered);

  // random garbage with a run of sync numbers, then two good packets
  Bytes s(1 << 18);
  for (auto& b : s)
    b = static_cast<std::uint8_t>(rng());
  for (int k = 0; k < 5000; ++k)
    s.push_back(k % 2 == 0 ? 0x54 : 0xFE);
  const std::uint64_t at = s.size();
  const Bytes p = packet(Bytes(100, 0x41), true);
  s.insert(s.end(), p.begin(), p.end());
  s.insert(s.end(), p.begin(), p.end());
  buffered = 0;
  events = frame(s, 65536, &buffered);
  check_tiles(s, events);
  if (buffered > 65535) fail("buffer over one packet", buffered);
  int found = 0;
  for (const Event& e : events)
    if (e.is_packet() && (e.offset == at || e.offset == at + p.size())) ++found;
  if (found != 2) fail("packets after a sync run were lost", at);

  // one 65535-byte packet, a byte at a time and whole
  const Bytes big = packet(Bytes(65535 - 22, 0x78), false);
  for (std::size_t chunk : {std::size_t{1}, std::size_t{7}, big.size()}) {
    buffered = 0;
    events = frame(big, chunk, &buffered);
    if (events.size() != 1 || !events[0].is_packet() || events[0].data != big)
      fail("the 65535-byte packet is not one packet", chunk);
    if (buffered > 65535) fail("buffer over one packet", buffered);
  }

  // StreamReader over an istream gives the Framer's events
  std::string text(s.begin(), s.end());
  std::istringstream in(text);
  imc::framing::StreamReader reader(in, 1000);
  std::vector<Event> read;
  Event e;
  while (reader.next(e))
    read.push_back(e);
  if (!(read == frame(s, 4096))) fail("StreamReader differs from Framer", read.size());
}

}  // namespace

int main() {
  std::mt19937_64 rng(20261217);
  property(rng, 3000);
  hostile(rng);
  if (failures != 0) return 1;
  std::printf("ok\n");
  return 0;
}
