// Decode and encode speed of the generated C++ codec, each beside a floor
// measured in the same run: copying the packet's bytes and computing their
// CRC-16 with the runtime's own CRC (what any decoder must at least do).
//
// imc-bench [seconds per figure]
//
// Times are this thread's CPU time (CLOCK_THREAD_CPUTIME_ID), so that other
// work on a shared machine does not count; wall time would.
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "imc/imc.hpp"

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

volatile std::uint32_t sink;  // keeps results alive

/// Runs f in batches until `seconds` have passed; returns nanoseconds per call.
template <class F>
double time_per_call(double seconds, F&& f) {
  for (int i = 0; i < 1000; ++i)
    f();  // warm up
  std::size_t calls = 0;
  std::size_t batch = 1000;
  const double start = cpu_seconds();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (std::size_t i = 0; i < batch; ++i)
      f();
    calls += batch;
    elapsed = cpu_seconds() - start;
  }
  return elapsed * 1e9 / static_cast<double>(calls);
}

imc::EstimatedState estimated_state() {
  imc::EstimatedState m;
  m.header.timestamp = 1700000000.25;
  m.header.src = 0x1234;
  m.header.src_ent = 7;
  m.header.dst = 0x5678;
  m.header.dst_ent = 9;
  m.lat = 0.7188;
  m.lon = -0.1525;
  m.height = 12.5;
  m.x = 10.25f;
  m.y = -3.5f;
  m.z = 1.75f;
  m.phi = 0.01f;
  m.theta = -0.02f;
  m.psi = 1.57f;
  m.u = 1.2f;
  m.v = 0.1f;
  m.w = -0.05f;
  m.vx = 1.1f;
  m.vy = 0.2f;
  m.vz = -0.04f;
  m.p = 0.001f;
  m.q = 0.002f;
  m.r = 0.003f;
  m.depth = 5.5f;
  m.alt = 20.25f;
  return m;
}

/// A TrexPlan of 10 tokens with 5 attributes each: a 1015-byte packet.
imc::TrexPlan trex_plan() {
  imc::TrexPlan plan;
  plan.header.timestamp = 1700000000.5;
  plan.reactor = "navigator";
  for (int t = 0; t < 10; ++t) {
    imc::TrexToken token;
    token.timeline = "estate";
    token.predicate = "At_" + std::to_string(t);
    for (int a = 0; a < 5; ++a) {
      imc::TrexAttribute attr;
      attr.name = "a" + std::to_string(a);
      attr.attr_type = imc::TrexAttribute::AttrType::FLOAT;
      attr.min = "-1";
      attr.max = std::to_string(100 + a);
      token.attributes.emplace_back(std::move(attr));
    }
    plan.tokens.emplace_back(std::move(token));
  }
  return plan;
}

struct Figures {
  double floor_ns, decode_ns, decode_reuse_ns, encode_ns;
};

template <class M>
Figures measure(const M& message, double seconds, std::size_t& size) {
  std::vector<std::uint8_t> packet = *imc::encode(message);
  size = packet.size();
  std::vector<std::uint8_t> copy(packet.size());
  Figures f{};
  f.floor_ns = time_per_call(seconds, [&] {
    std::memcpy(copy.data(), packet.data(), packet.size());
    sink = imc::crc16(copy.data(), copy.size() - 2);
  });
  f.decode_ns = time_per_call(seconds, [&] {
    auto m = imc::decode(packet);
    sink = m.ok() ? (*m)->message_id() : 0;
  });
  M into;
  f.decode_reuse_ns = time_per_call(
      seconds, [&] { sink = static_cast<std::uint32_t>(imc::decode(packet, into).code); });
  if (!(into == message)) {
    std::fprintf(stderr, "imc-bench: %s does not round-trip\n", M::ABBREV.data());
    std::exit(1);
  }
  std::vector<std::uint8_t> out;
  f.encode_ns = time_per_call(
      seconds, [&] { sink = static_cast<std::uint32_t>(imc::encode(message, out).code); });
  return f;
}

void report(const char* name, std::size_t size, const Figures& f) {
  auto line = [&](const char* what, double ns) {
    const double per_s = 1e9 / ns;
    std::printf("  %-22s %9.1f ns  %12.0f /s  %8.1f MB/s  %5.2fx floor\n", what, ns, per_s,
                per_s * static_cast<double>(size) / 1e6, ns / f.floor_ns);
  };
  std::printf("%s (%zu-byte packet)\n", name, size);
  line("floor (copy + CRC-16)", f.floor_ns);
  line("decode", f.decode_ns);
  line("decode (reused msg)", f.decode_reuse_ns);
  line("encode", f.encode_ns);
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 0.5;

  std::size_t es_size = 0;
  std::size_t tp_size = 0;
  const Figures es = measure(estimated_state(), seconds, es_size);
  const Figures tp = measure(trex_plan(), seconds, tp_size);
  report("EstimatedState", es_size, es);
  report("TrexPlan", tp_size, tp);

  std::vector<std::uint8_t> block(64 * 1024);
  for (std::size_t i = 0; i < block.size(); ++i)
    block[i] = static_cast<std::uint8_t>(i * 131 + 7);
  const double crc_ns =
      time_per_call(seconds, [&] { sink = imc::crc16(block.data(), block.size()); });
  const char check[] = "123456789";
  std::printf("CRC-16: %.2f GB/s (check value 0x%04X)\n",
              static_cast<double>(block.size()) / crc_ns,
              imc::crc16(reinterpret_cast<const std::uint8_t*>(check), 9));
  return 0;
}
