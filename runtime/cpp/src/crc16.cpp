// CRC-16/ARC, slicing-by-8: eight 256-entry tables, built at compile time,
// let the loop fold eight bytes per step.
#include "imc/crc16.hpp"

#include <array>
#include <cstring>

#include "imc/wire.hpp"

namespace imc {
namespace {

using Tables = std::array<std::array<std::uint16_t, 256>, 8>;

constexpr Tables make_tables() {
  Tables t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned crc = i;
    for (int bit = 0; bit < 8; ++bit)
      crc = (crc & 1u) ? (crc >> 1) ^ 0xA001u : crc >> 1;
    t[0][i] = static_cast<std::uint16_t>(crc);
  }
  for (unsigned i = 0; i < 256; ++i) {
    for (std::size_t k = 1; k < 8; ++k) {
      const std::uint16_t prev = t[k - 1][i];
      t[k][i] = static_cast<std::uint16_t>((prev >> 8) ^ t[0][prev & 0xFFu]);
    }
  }
  return t;
}

constexpr Tables tables = make_tables();

}  // namespace

std::uint16_t crc16(const std::uint8_t* data, std::size_t size, std::uint16_t crc) noexcept {
  std::uint32_t c = crc;
  while (size >= 8) {
    std::uint64_t word;
    std::memcpy(&word, data, 8);
    if constexpr (host_byte_order() == ByteOrder::big) word = detail::byteswap(word);
    word ^= c;
    c = tables[7][word & 0xFFu] ^ tables[6][(word >> 8) & 0xFFu] ^ tables[5][(word >> 16) & 0xFFu] ^
        tables[4][(word >> 24) & 0xFFu] ^ tables[3][(word >> 32) & 0xFFu] ^
        tables[2][(word >> 40) & 0xFFu] ^ tables[1][(word >> 48) & 0xFFu] ^ tables[0][word >> 56];
    data += 8;
    size -= 8;
  }
  while (size-- > 0)
    c = (c >> 8) ^ tables[0][(c ^ *data++) & 0xFFu];
  return static_cast<std::uint16_t>(c);
}

}  // namespace imc
