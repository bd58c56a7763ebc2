// CRC-16/ARC, two ways that give the same result on every input:
//
// - slicing-by-16: sixteen 256-entry tables, built at compile time, fold
//   sixteen bytes per step. Only the first two bytes of each step depend on
//   the running CRC, so the other fourteen lookups do not wait for it. It runs
//   everywhere, and takes the inputs under 64 bytes.
// - folding by carry-less multiplication (x86-64): 16-byte blocks are folded
//   into accumulators by PCLMULQDQ, four accumulators of 16 bytes (64 bytes a
//   step; AVX encoding), or with VPCLMULQDQ four of 64 bytes (256 a step); the accumulators
//   are folded into one, the last partial block joined to it, and the CRC of
//   the resulting 16 bytes is taken by two more folds and Barrett's reduction
//   (as the Rust runtime does). Chosen once at run time by the CPU's features. The constants and
//   why they are what they are: scripts/crc16_fold_constants.py.
#include "imc/crc16.hpp"

#include <array>
#include <cstring>

#include "imc/wire.hpp"

// The folding needs x86 and GCC's or Clang's target attributes; elsewhere, or
// built with -DIMC_CRC16_CLMUL=0, the table method alone.
#ifndef IMC_CRC16_CLMUL
#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define IMC_CRC16_CLMUL 1
#else
#define IMC_CRC16_CLMUL 0
#endif
#endif
#if IMC_CRC16_CLMUL
#include <immintrin.h>
#endif

namespace imc {
namespace {

constexpr std::size_t slices = 16;
using Tables = std::array<std::array<std::uint16_t, 256>, slices>;

/// t[k][i]: the CRC of byte i followed by k zero bytes.
constexpr Tables make_tables() {
  Tables t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned crc = i;
    for (int bit = 0; bit < 8; ++bit)
      crc = (crc & 1u) ? (crc >> 1) ^ 0xA001u : crc >> 1;
    t[0][i] = static_cast<std::uint16_t>(crc);
  }
  for (unsigned i = 0; i < 256; ++i) {
    for (std::size_t k = 1; k < slices; ++k) {
      const std::uint16_t prev = t[k - 1][i];
      t[k][i] = static_cast<std::uint16_t>((prev >> 8) ^ t[0][prev & 0xFFu]);
    }
  }
  return t;
}

constexpr Tables tables = make_tables();

std::uint64_t load_le64(const std::uint8_t* p) noexcept {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  if constexpr (host_byte_order() == ByteOrder::big) v = detail::byteswap(v);
  return v;
}

/// The table lookup of byte `byte` of w through table `table`.
std::uint32_t look(std::uint64_t w, int byte, std::size_t table) noexcept {
  return tables[table][(w >> (8 * byte)) & 0xFFu];
}

/// Slicing-by-16.
std::uint16_t crc16_table(const std::uint8_t* data, std::size_t size, std::uint16_t crc) noexcept {
  std::uint32_t c = crc;
  while (size >= 16) {
    const std::uint64_t w0 = load_le64(data);
    const std::uint64_t w1 = load_le64(data + 8);
    // Bytes 2..15 do not depend on the CRC so far: look them up first, as
    // independent pairs; then bytes 0 and 1, xored with the CRC.
    const std::uint32_t rest =
        ((look(w0, 2, 13) ^ look(w0, 3, 12)) ^ (look(w0, 4, 11) ^ look(w0, 5, 10))) ^
        ((look(w0, 6, 9) ^ look(w0, 7, 8)) ^ (look(w1, 0, 7) ^ look(w1, 1, 6))) ^
        ((look(w1, 2, 5) ^ look(w1, 3, 4)) ^ (look(w1, 4, 3) ^ look(w1, 5, 2))) ^
        (look(w1, 6, 1) ^ look(w1, 7, 0));
    const std::uint64_t head = w0 ^ c;
    c = rest ^ look(head, 0, 15) ^ look(head, 1, 14);
    data += 16;
    size -= 16;
  }
  if (size >= 8) {
    const std::uint64_t w = load_le64(data);
    const std::uint32_t rest = ((look(w, 2, 5) ^ look(w, 3, 4)) ^ (look(w, 4, 3) ^ look(w, 5, 2))) ^
                               (look(w, 6, 1) ^ look(w, 7, 0));
    const std::uint64_t head = w ^ c;
    c = rest ^ look(head, 0, 7) ^ look(head, 1, 6);
    data += 8;
    size -= 8;
  }
  while (size-- > 0)
    c = (c >> 8) ^ tables[0][(c ^ *data++) & 0xFFu];
  return static_cast<std::uint16_t>(c);
}

#if IMC_CRC16_CLMUL

// --- folding by carry-less multiplication -------------------------------------
//
// A 16-byte block loaded little-endian stands for the polynomial whose x^(127-i)
// coefficient is bit i of the register (the CRC is reflected). Folding an
// accumulator by D bits multiplies its low half by k_low = x^(D+63) mod P and
// its high half by k_high = x^(D-1) mod P, each stored reflected in 64 bits
// (see scripts/crc16_fold_constants.py, which prints these):
//
//   D     k_low               k_high
constexpr std::uint64_t k128_low = 0xCCD0000000000000u, k128_high = 0xC100000000000000u;
constexpr std::uint64_t k256_low = 0xC991000000000000u, k256_high = 0x5001000000000000u;
constexpr std::uint64_t k384_low = 0xAAA4000000000000u, k384_high = 0xAC91000000000000u;
constexpr std::uint64_t k512_low = 0xC450000000000000u, k512_high = 0x8101000000000000u;
constexpr std::uint64_t k1024_low = 0xCDD1000000000000u, k1024_high = 0xD000000000000000u;
constexpr std::uint64_t k1536_low = 0x5F79000000000000u, k1536_high = 0xF4D1000000000000u;
constexpr std::uint64_t k2048_low = 0xC540000000000000u, k2048_high = 0x5100000000000000u;

// The 128-bit code is built for AVX too: in its VEX encoding the fold runs
// twice as fast as in the SSE one on a Zen 5 (16 against 8 GB/s).
#define IMC_CRC16_PCLMUL __attribute__((target("pclmul,avx")))
#define IMC_CRC16_VPCLMUL __attribute__((target("pclmul,avx,avx2,avx512f,avx512bw,vpclmulqdq")))

IMC_CRC16_PCLMUL inline __m128i pair(std::uint64_t low, std::uint64_t high) noexcept {
  return _mm_set_epi64x(static_cast<long long>(high), static_cast<long long>(low));
}

IMC_CRC16_PCLMUL inline __m128i load128(const std::uint8_t* p) noexcept {
  return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
}

/// x folded by the distance of k (pair(k_low, k_high)), xored with `next`.
IMC_CRC16_PCLMUL inline __m128i fold128(__m128i x, __m128i k, __m128i next) noexcept {
  return _mm_xor_si128(
      _mm_xor_si128(_mm_clmulepi64_si128(x, k, 0x00), _mm_clmulepi64_si128(x, k, 0x11)), next);
}

/// Byte masks for _mm_shuffle_epi8: 16 bytes from offset n move a register's
/// bytes 16 - n places up (zeros below), from offset 16 + n, n places down.
alignas(64) constexpr std::uint8_t shift_masks[48] = {
    0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80,
    0,    1,    2,    3,    4,    5,    6,    7,    8,    9,    10,   11,   12,   13,   14,   15,
    0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80};

// (x^96 mod P and x^64 mod P, each reflected in 33 bits; Barrett's
// floor(x^80 / P) - x^64 reflected in 64): reduce's constants, which
// scripts/crc16_fold_constants.py derives and explains.
constexpr std::uint64_t reduce_q1 = 0x185520000u, reduce_q0 = 0x191020000u,
                        reduce_mu = 0xF87FF5FFE7FFDFFFu;

/// The CRC-16 (from 0) of the 16 bytes x, by carry-less multiplication: the
/// low half's two 32-bit quarters folded onto the high half (64 bits
/// congruent to x mod P), then Barrett's reduction of those 64 bits times
/// x^16. Three multiplications, two of them side by side, where the table
/// took sixteen look-ups after a store and two loads.
IMC_CRC16_PCLMUL inline std::uint16_t reduce(__m128i x) noexcept {
  const __m128i k = pair(reduce_q1, reduce_q0);
  const __m128i low_quarter = _mm_and_si128(x, _mm_set_epi64x(0, 0xFFFFFFFF));
  const __m128i v =
      _mm_xor_si128(_mm_xor_si128(_mm_clmulepi64_si128(low_quarter, k, 0x00),
                                  _mm_clmulepi64_si128(_mm_srli_epi64(x, 32), k, 0x10)),
                    _mm_srli_si128(x, 8));
  const __m128i p =
      _mm_clmulepi64_si128(v, _mm_set_epi64x(0, static_cast<long long>(reduce_mu)), 0x00);
  // The quotient's reflected low 64 bits, v ^ p << 1: its low 16 terms are
  // its top 16 bits (taken as a 16-bit word, which 32-bit x86 has too).
  const auto q =
      static_cast<std::uint32_t>(_mm_extract_epi16(_mm_xor_si128(v, _mm_slli_epi64(p, 1)), 3));
  // The low 16 terms of q * P: P's low terms reflected are 0xA001.
  return static_cast<std::uint16_t>((q ^ (q << 13) ^ (q << 15)) >> 15);
}

/// The CRC of the message whose full 16-byte blocks x holds folded and whose
/// last n (< 16) bytes end at `end`, at least 16 bytes into the message.
/// Leading zero bytes do not change a CRC that starts at 0, so x's 16 bytes
/// and the tail, after 16 - n zero bytes, are two blocks: the first is x moved
/// 16 - n bytes up, the second x's top n bytes moved down with the tail above
/// them (the message's last 16 bytes, of which the tail is the top n). One
/// more fold leaves 16 bytes, whose CRC reduce takes.
IMC_CRC16_PCLMUL std::uint16_t finish128(__m128i x, const std::uint8_t* end,
                                         std::size_t n) noexcept {
  if (n != 0) {
    const __m128i up = load128(shift_masks + n);
    const __m128i down = load128(shift_masks + 16 + n);
    const __m128i first = _mm_shuffle_epi8(x, up);
    // up's bytes under 16 - n have their top bit set: there, x's moved down.
    const __m128i second = _mm_blendv_epi8(load128(end - 16), _mm_shuffle_epi8(x, down), up);
    x = fold128(first, pair(k128_low, k128_high), second);
  }
  return reduce(x);
}

/// The 16-byte blocks from p on folded into x (16 a step), then finish128.
IMC_CRC16_PCLMUL std::uint16_t blocks128(__m128i x, const std::uint8_t* p,
                                         std::size_t size) noexcept {
  const __m128i k128 = pair(k128_low, k128_high);
  while (size >= 16) {
    x = fold128(x, k128, load128(p));
    p += 16;
    size -= 16;
  }
  return finish128(x, p + size, size);
}

/// PCLMULQDQ: four 16-byte accumulators, 64 bytes a step. size >= 16.
IMC_CRC16_PCLMUL std::uint16_t crc16_pclmul(const std::uint8_t* p, std::size_t size,
                                            std::uint16_t crc) noexcept {
  if (size < 16) return crc16_table(p, size, crc);
  __m128i x0 = _mm_xor_si128(load128(p), _mm_cvtsi32_si128(crc));
  if (size >= 64) {
    __m128i x1 = load128(p + 16);
    __m128i x2 = load128(p + 32);
    __m128i x3 = load128(p + 48);
    p += 64;
    size -= 64;
    const __m128i k512 = pair(k512_low, k512_high);
    while (size >= 64) {
      x0 = fold128(x0, k512, load128(p));
      x1 = fold128(x1, k512, load128(p + 16));
      x2 = fold128(x2, k512, load128(p + 32));
      x3 = fold128(x3, k512, load128(p + 48));
      p += 64;
      size -= 64;
    }
    // x0 is 48 bytes ahead of x3, x1 32, x2 16.
    const __m128i zero = _mm_setzero_si128();
    x0 = _mm_xor_si128(_mm_xor_si128(fold128(x0, pair(k384_low, k384_high), zero),
                                     fold128(x1, pair(k256_low, k256_high), zero)),
                       fold128(x2, pair(k128_low, k128_high), x3));
  } else {
    p += 16;
    size -= 16;
  }
  return blocks128(x0, p, size);
}

IMC_CRC16_VPCLMUL inline __m512i load512(const std::uint8_t* p) noexcept {
  return _mm512_loadu_si512(p);
}

/// Each 16-byte lane of x folded by the distance of its lane of k, xored with `next`.
IMC_CRC16_VPCLMUL inline __m512i fold512(__m512i x, __m512i k, __m512i next) noexcept {
  // 0x96: the xor of the three operands.
  return _mm512_ternarylogic_epi64(_mm512_clmulepi64_epi128(x, k, 0x00),
                                   _mm512_clmulepi64_epi128(x, k, 0x11), next, 0x96);
}

IMC_CRC16_VPCLMUL inline __m512i pair512(std::uint64_t low, std::uint64_t high) noexcept {
  const auto l = static_cast<long long>(low);
  const auto h = static_cast<long long>(high);
  return _mm512_set_epi64(h, l, h, l, h, l, h, l);
}

/// Lane i (0 to 3) of z. (The masked form: GCC 12's unmasked one warns of its
/// own uninitialised operand.)
template <int i>
IMC_CRC16_VPCLMUL inline __m128i lane(__m512i z) noexcept {
  return _mm512_maskz_extracti32x4_epi32(0xF, z, i);
}

/// VPCLMULQDQ: four 64-byte accumulators, 256 bytes a step; under 256 bytes, PCLMULQDQ.
IMC_CRC16_VPCLMUL std::uint16_t crc16_vpclmul(const std::uint8_t* p, std::size_t size,
                                              std::uint16_t crc) noexcept {
  if (size < 256) return crc16_pclmul(p, size, crc);
  const __m512i first = _mm512_set_epi64(0, 0, 0, 0, 0, 0, 0, crc);
  __m512i z0 = _mm512_xor_si512(load512(p), first);
  __m512i z1 = load512(p + 64);
  __m512i z2 = load512(p + 128);
  __m512i z3 = load512(p + 192);
  p += 256;
  size -= 256;
  const __m512i k2048 = pair512(k2048_low, k2048_high);
  while (size >= 256) {
    z0 = fold512(z0, k2048, load512(p));
    z1 = fold512(z1, k2048, load512(p + 64));
    z2 = fold512(z2, k2048, load512(p + 128));
    z3 = fold512(z3, k2048, load512(p + 192));
    p += 256;
    size -= 256;
  }
  // Into one 64-byte accumulator (z0 is 192 bytes ahead of z3, z1 128, z2 64) ...
  const __m512i zero = _mm512_setzero_si512();
  __m512i z = _mm512_ternarylogic_epi64(fold512(z0, pair512(k1536_low, k1536_high), zero),
                                        fold512(z1, pair512(k1024_low, k1024_high), zero),
                                        fold512(z2, pair512(k512_low, k512_high), z3), 0x96);
  const __m512i k512 = pair512(k512_low, k512_high);
  while (size >= 64) {
    z = fold512(z, k512, load512(p));
    p += 64;
    size -= 64;
  }
  // ... then its four lanes into one (lane 0 is 48 bytes ahead of lane 3).
  const __m512i lanes =
      _mm512_set_epi64(0, 0, static_cast<long long>(k128_high), static_cast<long long>(k128_low),
                       static_cast<long long>(k256_high), static_cast<long long>(k256_low),
                       static_cast<long long>(k384_high), static_cast<long long>(k384_low));
  const __m512i t = fold512(z, lanes, zero);  // lane 3: multiplied by 0
  const __m128i x =
      _mm_xor_si128(_mm_xor_si128(lane<0>(t), lane<1>(t)), _mm_xor_si128(lane<2>(t), lane<3>(z)));
  return blocks128(x, p, size);
}

#undef IMC_CRC16_PCLMUL
#undef IMC_CRC16_VPCLMUL

#endif  // IMC_CRC16_CLMUL

using Crc16Fn = std::uint16_t (*)(const std::uint8_t*, std::size_t, std::uint16_t) noexcept;

Crc16Fn function_of(detail::Crc16Method method) noexcept {
  switch (method) {
#if IMC_CRC16_CLMUL
    case detail::Crc16Method::pclmul:
      return &crc16_pclmul;
    case detail::Crc16Method::vpclmul:
      return &crc16_vpclmul;
#endif
    default:
      return &crc16_table;
  }
}

/// Below this many bytes, the table method (it is as fast there, and needs no fold to finish).
constexpr std::size_t min_fold_size = 64;

}  // namespace

namespace detail {

bool crc16_supported(Crc16Method method) noexcept {
  switch (method) {
    case Crc16Method::table:
      return true;
#if IMC_CRC16_CLMUL
    case Crc16Method::pclmul:
      __builtin_cpu_init();
      return __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("avx");
    case Crc16Method::vpclmul:
      __builtin_cpu_init();
      return crc16_supported(Crc16Method::pclmul) && __builtin_cpu_supports("avx2") &&
             __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("vpclmulqdq");
#endif
    default:
      return false;
  }
}

Crc16Method crc16_method() noexcept {
  static const Crc16Method best = crc16_supported(Crc16Method::vpclmul)  ? Crc16Method::vpclmul
                                  : crc16_supported(Crc16Method::pclmul) ? Crc16Method::pclmul
                                                                         : Crc16Method::table;
  return best;
}

std::uint16_t crc16_by(Crc16Method method, const std::uint8_t* data, std::size_t size,
                       std::uint16_t crc) noexcept {
  return function_of(method)(data, size, crc);
}

}  // namespace detail

std::uint16_t crc16(const std::uint8_t* data, std::size_t size, std::uint16_t crc) noexcept {
  if (size < min_fold_size) return crc16_table(data, size, crc);
  static const Crc16Fn best = function_of(detail::crc16_method());
  return best(data, size, crc);
}

}  // namespace imc
