// Error kinds of the IMC codec, returned as values (no exceptions on the decode path).
#pragma once

#include <string_view>
#include <utility>

namespace imc {

/// The closed set of things that can go wrong reading or writing a packet.
enum class Errc : unsigned char {
  ok = 0,
  // decode
  bad_sync,         ///< the first two bytes are not the sync number in either byte order
  truncated,        ///< the buffer is shorter than the header, or than 20 + size + 2
  bad_crc,          ///< the CRC-16 does not match
  unknown_message,  ///< the packet's message id is not in the spec
  bad_payload,      ///< a length, count or inline id runs past the payload (or strict leftovers)
  bad_inline,       ///< an inline message of an unknown id or of a type the field does not allow
  too_deep,         ///< inline messages nest deeper than the limit
  // encode
  out_of_range,  ///< an integer outside its type
  too_long,      ///< the packet would pass 65535 bytes
  bad_value,     ///< a value of the wrong type or an unknown key (JSON)
};

/// The name of an error kind as the conformance protocol spells it ("bad_crc").
std::string_view error_name(Errc code) noexcept;

/// An error kind and a short static description of where it happened.
struct Error {
  Errc code = Errc::ok;
  const char* detail = "";

  constexpr Error() = default;
  constexpr Error(Errc c, const char* d = "")
      : code(c), detail(d) {}  // NOLINT: implicit on purpose
  constexpr explicit operator bool() const noexcept { return code != Errc::ok; }
};

/// A value or an error.
template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit on purpose
  Result(Error error) : error_(error) {}         // NOLINT: implicit on purpose
  Result(Errc code) : error_(code) {}            // NOLINT: implicit on purpose

  bool ok() const noexcept { return error_.code == Errc::ok; }
  explicit operator bool() const noexcept { return ok(); }
  const Error& error() const noexcept { return error_; }

  T& value() & noexcept { return value_; }
  const T& value() const& noexcept { return value_; }
  T&& value() && noexcept { return std::move(value_); }
  T& operator*() & noexcept { return value_; }
  const T& operator*() const& noexcept { return value_; }
  T&& operator*() && noexcept { return std::move(value_); }
  T* operator->() noexcept { return &value_; }
  const T* operator->() const noexcept { return &value_; }

 private:
  T value_{};
  Error error_{};
};

}  // namespace imc
