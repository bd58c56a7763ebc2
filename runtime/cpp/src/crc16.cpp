// CRC-16/ARC, slicing-by-16: sixteen 256-entry tables, built at compile time,
// fold sixteen bytes per step. Only the first two bytes of each step depend on
// the running CRC, so the other fourteen lookups do not wait for it.
#include "imc/crc16.hpp"

#include <array>
#include <cstring>

#include "imc/wire.hpp"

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

}  // namespace

std::uint16_t crc16(const std::uint8_t* data, std::size_t size, std::uint16_t crc) noexcept {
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

}  // namespace imc
