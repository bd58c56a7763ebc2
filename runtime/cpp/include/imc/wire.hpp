// Byte order and the bounded reader/writer the generated codecs are built on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "imc/error.hpp"

/// Forces the compiler to inline a small function of the codec (the field
/// decoder's reads), where its heuristics at -O2 would keep a call and with
/// it the cursor in memory.
#if defined(_MSC_VER) && !defined(__clang__)
#define IMC_ALWAYS_INLINE __forceinline
#else
#define IMC_ALWAYS_INLINE inline __attribute__((always_inline))
#endif

/// Tells the compiler which way a branch of the codec mostly goes, so that
/// it lays that way out straight.
#if defined(__GNUC__) || defined(__clang__)
#define IMC_LIKELY(x) __builtin_expect(!!(x), 1)
#define IMC_UNLIKELY(x) __builtin_expect(!!(x), 0)
#else
#define IMC_LIKELY(x) (x)
#define IMC_UNLIKELY(x) (x)
#endif

namespace imc {

/// The order of the bytes of every multi-byte value of a packet, CRC included.
enum class ByteOrder : unsigned char { little, big };

/// The byte order of the machine running this code.
constexpr ByteOrder host_byte_order() noexcept {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  return ByteOrder::big;
#else
  return ByteOrder::little;
#endif
}

/// A read-only view of bytes (what C++20 calls std::span<const std::uint8_t>).
class ByteView {
 public:
  constexpr ByteView() = default;
  constexpr ByteView(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  ByteView(const std::vector<std::uint8_t>& bytes)  // NOLINT: implicit on purpose
      : data_(bytes.data()), size_(bytes.size()) {}

  constexpr const std::uint8_t* data() const noexcept { return data_; }
  constexpr std::size_t size() const noexcept { return size_; }
  constexpr const std::uint8_t* begin() const noexcept { return data_; }
  constexpr const std::uint8_t* end() const noexcept { return data_ + size_; }

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

namespace detail {

constexpr std::uint16_t byteswap(std::uint16_t v) noexcept {
  return static_cast<std::uint16_t>((v >> 8) | (v << 8));
}
constexpr std::uint32_t byteswap(std::uint32_t v) noexcept {
  return ((v & 0x000000FFu) << 24) | ((v & 0x0000FF00u) << 8) | ((v & 0x00FF0000u) >> 8) |
         ((v & 0xFF000000u) >> 24);
}
constexpr std::uint64_t byteswap(std::uint64_t v) noexcept {
  return (static_cast<std::uint64_t>(byteswap(static_cast<std::uint32_t>(v))) << 32) |
         byteswap(static_cast<std::uint32_t>(v >> 32));
}

/// The unsigned integer of the same size as T (T an integer, enum or float).
template <std::size_t N>
struct UintOfSize;
template <>
struct UintOfSize<1> {
  using type = std::uint8_t;
};
template <>
struct UintOfSize<2> {
  using type = std::uint16_t;
};
template <>
struct UintOfSize<4> {
  using type = std::uint32_t;
};
template <>
struct UintOfSize<8> {
  using type = std::uint64_t;
};
template <class T>
using UintOf = typename UintOfSize<sizeof(T)>::type;

template <class T>
constexpr bool is_scalar_v = std::is_arithmetic_v<T> || std::is_enum_v<T>;

/// Reads a scalar at p, swapping its bytes when asked.
template <class T>
IMC_ALWAYS_INLINE void load(const std::uint8_t* p, bool swap, T& value) noexcept {
  static_assert(is_scalar_v<T>);
  if constexpr (sizeof(T) == 1) {
    std::memcpy(&value, p, 1);
  } else {
    UintOf<T> bits;
    std::memcpy(&bits, p, sizeof bits);
    if (swap) bits = byteswap(bits);
    std::memcpy(&value, &bits, sizeof bits);
  }
}

/// Writes a scalar at p, swapping its bytes when asked.
template <class T>
IMC_ALWAYS_INLINE void store(std::uint8_t* p, bool swap, T value) noexcept {
  static_assert(is_scalar_v<T>);
  if constexpr (sizeof(T) == 1) {
    std::memcpy(p, &value, 1);
  } else {
    UintOf<T> bits;
    std::memcpy(&bits, &value, sizeof bits);
    if (swap) bits = byteswap(bits);
    std::memcpy(p, &bits, sizeof bits);
  }
}

/// Copies n bytes, sizeof(Word) <= n <= 2 * sizeof(Word), as two Word moves
/// that overlap in the middle.
template <class Word>
IMC_ALWAYS_INLINE void copy_two_words(std::uint8_t* to, const std::uint8_t* from,
                                      std::size_t n) noexcept {
  Word head;
  Word tail;
  std::memcpy(&head, from, sizeof(Word));
  std::memcpy(&tail, from + n - sizeof(Word), sizeof(Word));
  std::memcpy(to, &head, sizeof(Word));
  std::memcpy(to + n - sizeof(Word), &tail, sizeof(Word));
}

/// Copies n bytes; up to 16 of them without a call to memcpy (most strings are short).
IMC_ALWAYS_INLINE void copy_short(std::uint8_t* to, const std::uint8_t* from,
                                  std::size_t n) noexcept {
  if (n > 16) {
    std::memcpy(to, from, n);
  } else if (n >= 8) {
    copy_two_words<std::uint64_t>(to, from, n);
  } else if (n >= 4) {
    copy_two_words<std::uint32_t>(to, from, n);
  } else if (n != 0) {
    to[0] = from[0];
    to[n / 2] = from[n / 2];
    to[n - 1] = from[n - 1];
  }
}

}  // namespace detail

/// Reads values from a payload, never past its end. Every multi-byte value is
/// swapped when the packet's byte order is not the host's.
class Reader {
 public:
  Reader(const std::uint8_t* begin, const std::uint8_t* end, bool swap, unsigned max_depth)
      : p_(begin), end_(end), swap_(swap), max_depth_(max_depth) {}

  std::size_t remaining() const noexcept { return static_cast<std::size_t>(end_ - p_); }
  const std::uint8_t* position() const noexcept { return p_; }
  const std::uint8_t* end() const noexcept { return end_; }
  /// Moves to p, a position in the payload that a caller reading with a
  /// cursor of its own has checked and reached.
  void seek(const std::uint8_t* p) noexcept { p_ = p; }
  bool swaps() const noexcept { return swap_; }

  /// Reads a scalar without a bounds check: the caller checked remaining().
  template <class T>
  void get_unchecked(T& value) noexcept {
    detail::load(p_, swap_, value);
    p_ += sizeof(T);
  }

  /// Reads a scalar, or fails with bad_payload when the payload ends first.
  template <class T>
  bool get(T& value, const char* where) noexcept {
    if (remaining() < sizeof(T)) return fail(Errc::bad_payload, where);
    get_unchecked(value);
    return true;
  }

  /// Steps over n bytes the caller checked are there.
  void skip(std::size_t n) noexcept { p_ += n; }

  /// Steps into an inline message; fails with too_deep when it would be
  /// deeper than max_depth (the top-level message is depth 1).
  bool enter(const char* where) noexcept {
    if (depth_ >= max_depth_) return fail(Errc::too_deep, where);
    ++depth_;
    return true;
  }
  void leave() noexcept { --depth_; }

  bool fail(Errc code, const char* where) noexcept {
    error_ = Error(code, where);
    return false;
  }
  const Error& error() const noexcept { return error_; }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
  bool swap_;
  unsigned depth_ = 1;  // the top-level message is depth 1
  unsigned max_depth_;
  Error error_{};
};

/// Writes values into a buffer that the caller sized with the message's
/// payload_size(), so it never checks bounds. Given the buffer's end, a
/// field writer may store a whole word past a field where that many bytes
/// are left (room()): the fields that follow overwrite them.
class Writer {
 public:
  /// A writer that knows no end: room() is always 0.
  Writer(std::uint8_t* out, bool swap, unsigned max_depth)
      : p_(out), end_(out), swap_(swap), max_depth_(max_depth) {}
  /// A writer of the buffer [out, end).
  Writer(std::uint8_t* out, std::uint8_t* end, bool swap, unsigned max_depth)
      : p_(out), end_(end), swap_(swap), max_depth_(max_depth) {}

  template <class T>
  void put(T value) noexcept {
    detail::store(p_, swap_, value);
    p_ += sizeof(T);
  }

  void put_bytes(const void* data, std::size_t size) noexcept {
    if (size != 0) std::memcpy(p_, data, size);
    p_ += size;
  }

  bool enter(const char* where) noexcept {
    if (depth_ >= max_depth_) return fail(Errc::too_deep, where);
    ++depth_;
    return true;
  }
  void leave() noexcept { --depth_; }

  bool fail(Errc code, const char* where) noexcept {
    error_ = Error(code, where);
    return false;
  }
  const Error& error() const noexcept { return error_; }
  std::uint8_t* position() const noexcept { return p_; }
  bool swaps() const noexcept { return swap_; }
  /// Steps over n bytes the caller wrote.
  void skip(std::size_t n) noexcept { p_ += n; }
  /// Moves on to p, where a caller writing through a cursor of its own stopped.
  void seek(std::uint8_t* p) noexcept { p_ = p; }
  /// The bytes from p to the buffer's end (0 when the writer knows no end).
  std::ptrdiff_t room(const std::uint8_t* p) const noexcept { return end_ - p; }

 private:
  std::uint8_t* p_;
  std::uint8_t* end_;
  bool swap_;
  unsigned depth_ = 1;  // the top-level message is depth 1
  unsigned max_depth_;
  Error error_{};
};

}  // namespace imc
