// The out-of-line parts of the generic codec (imc/codec.hpp), shared by every
// message type: encoding variable-length fields, and reading plaintext and
// rawdata bytes. (Inline messages of a type known only at run time are in
// src/packet.cpp, which the table-driven codec shares.)
#include "imc/codec.hpp"

#include <array>
#include <cstring>
#include <new>
#include <string>
#include <utility>

namespace imc::detail {

namespace {

/// The longest string a std::string holds without a heap block: 15 in
/// libstdc++ and in MSVC's library, 22 in libc++. (Zero until this file's
/// static initialisers have run: a string read before then takes assign.)
const std::size_t local_string_capacity = std::string().capacity();

/// Replaces s, which holds no heap block, by the N bytes at p (N no more
/// than local_string_capacity, so the constructor allocates nothing). With
/// N a constant, the constructor's copy is a few moves; assign would be a
/// call into the library and from there one to memcpy.
template <std::size_t N>
void construct_short(std::string& s, const std::uint8_t* p) noexcept {
  s.~basic_string();
  new (&s) std::string(reinterpret_cast<const char*>(p), N);
}

template <std::size_t... N>
constexpr std::array<void (*)(std::string&, const std::uint8_t*) noexcept, sizeof...(N)>
construct_short_table(std::index_sequence<N...>) noexcept {
  return {&construct_short<N>...};
}

/// construct_short<n> by n, for n < 16.
constexpr auto construct_short_by_size = construct_short_table(std::make_index_sequence<16>{});

/// Writes v's 2-byte length (swapped when Swap) and its bytes at p; returns the end.
template <bool Swap, class Bytes>
std::uint8_t* write_sized(std::uint8_t* p, const Bytes& v) noexcept {
  store(p, Swap, static_cast<std::uint16_t>(v.size()));
  copy_short(p + 2, reinterpret_cast<const std::uint8_t*>(v.data()), v.size());
  return p + 2 + v.size();
}

}  // namespace

template <bool Swap>
std::uint8_t* encode_text(std::uint8_t* p, const std::string& v) noexcept {
  return write_sized<Swap>(p, v);
}

template <bool Swap>
std::uint8_t* encode_bytes(std::uint8_t* p, const std::vector<std::uint8_t>& v) noexcept {
  return write_sized<Swap>(p, v);
}

template std::uint8_t* encode_text<false>(std::uint8_t*, const std::string&) noexcept;
template std::uint8_t* encode_text<true>(std::uint8_t*, const std::string&) noexcept;
template std::uint8_t* encode_bytes<false>(std::uint8_t*,
                                           const std::vector<std::uint8_t>&) noexcept;
template std::uint8_t* encode_bytes<true>(std::uint8_t*, const std::vector<std::uint8_t>&) noexcept;

void read_bytes(std::string& out, const std::uint8_t* p, std::size_t n, const std::uint8_t* end) {
  if (out.size() == n && n < 16 && end - p >= 16 && holds_a_word(out)) {
    overwrite_by_word(out, p, n);  // as FieldDecoder's leaves do in line
  } else if (out.size() == n) {
    copy_short(reinterpret_cast<std::uint8_t*>(&out[0]), p, n);
  } else if (n < 16 && end - p >= 16 && holds_no_block(out)) {
    remake_short(out, p, n);  // as FieldDecoder's leaves do in line
  } else if (n < construct_short_by_size.size() && n <= local_string_capacity &&
             out.capacity() <= local_string_capacity) {
    construct_short_by_size[n](out, p);  // out has no heap block to keep
  } else {
    out.assign(reinterpret_cast<const char*>(p), n);
  }
}

void read_bytes(std::vector<std::uint8_t>& out, const std::uint8_t* p, std::size_t n) {
  if (out.size() == n) {
    copy_short(out.data(), p, n);
  } else {
    out.assign(p, p + n);
  }
}

}  // namespace imc::detail
