// CRC-16/ARC (IBM): polynomial 0x8005 reflected (0xA001), initial value 0, no final xor.
#pragma once

#include <cstddef>
#include <cstdint>

namespace imc {

/// CRC-16 of `size` bytes, continuing from `crc` (0 to start). On x86-64 with
/// PCLMULQDQ and AVX, inputs of 64 bytes and more are folded by carry-less
/// multiplication (with VPCLMULQDQ over 512-bit registers where the CPU has
/// it), chosen once at run time; shorter ones, and every input elsewhere, go
/// through the table method (slicing-by-16). Every method gives the same CRC.
/// crc16("123456789") == 0xBB3D.
std::uint16_t crc16(const std::uint8_t* data, std::size_t size, std::uint16_t crc = 0) noexcept;

namespace detail {

/// The ways crc16 can compute the CRC.
enum class Crc16Method : unsigned char {
  table,    ///< slicing-by-16, everywhere
  pclmul,   ///< 128-bit carry-less multiplication (x86-64: PCLMULQDQ, AVX)
  vpclmul,  ///< 512-bit carry-less multiplication (x86-64: VPCLMULQDQ, AVX-512F/BW)
};

/// Whether this build and this CPU can run `method` (the table always).
bool crc16_supported(Crc16Method method) noexcept;

/// The method crc16 uses for inputs of 64 bytes and more (the best one supported).
Crc16Method crc16_method() noexcept;

/// The CRC-16 by `method` alone, whatever the input's length (for tests and
/// benchmarks); `method` must be supported.
std::uint16_t crc16_by(Crc16Method method, const std::uint8_t* data, std::size_t size,
                       std::uint16_t crc = 0) noexcept;

}  // namespace detail

}  // namespace imc
