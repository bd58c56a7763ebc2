// CRC-16/ARC (IBM): polynomial 0x8005 reflected (0xA001), initial value 0, no final xor.
#pragma once

#include <cstddef>
#include <cstdint>

namespace imc {

/// CRC-16 of `size` bytes, continuing from `crc` (0 to start). Slicing-by-16.
/// crc16("123456789") == 0xBB3D.
std::uint16_t crc16(const std::uint8_t* data, std::size_t size, std::uint16_t crc = 0) noexcept;

}  // namespace imc
