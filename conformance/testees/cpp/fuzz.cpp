// libFuzzer target for the generated C++ decoder (built by this directory's
// CMakeLists.txt with -DIMC_TESTEE_FUZZ=ON, clang only; see README.md).
//
// Each input is tried as a packet; as that packet with its CRC made right, so
// that a mutated packet (the corpus's vectors are good seeds) gets past the
// CRC; and as a payload framed in both byte orders with a valid CRC, its first
// two bytes the message id. Nothing may crash or trip the sanitizers, and
// whatever decodes must:
// - re-encode, in both byte orders, to packets that decode to the same bytes;
// - decode the same way into a message that held another packet of its type
//   (the reused-storage path), here the one before it in the same input;
// - write canonical JSON that reads back to itself.
// A broken property aborts with a message, which libFuzzer reports as a crash.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "imc/imc.hpp"
#include "imc/json.hpp"

namespace {

[[noreturn]] void broken(const char* what, const imc::Message& m) {
  std::fprintf(stderr, "imc-fuzz: %s (%s)\n", what, std::string(m.message_abbrev()).c_str());
  std::abort();
}

std::vector<std::uint8_t> encoded(const imc::Message& m, imc::ByteOrder order) {
  auto out = imc::encode(m, order);
  if (!out) broken("a decoded message does not encode", m);
  return std::move(*out);
}

/// The checks above for one packet; `previous` is the message of the last
/// packet of the input that decoded (or null), reused when it is of this
/// packet's type, and then replaced by this packet's.
void check(const std::vector<std::uint8_t>& packet, std::unique_ptr<imc::Message>& previous) {
  std::unique_ptr<imc::Message> next;
  for (const bool strict : {false, true}) {
    imc::DecodeOptions options;
    options.strict = strict;
    auto decoded = imc::decode(packet, options);
    if (!decoded) continue;
    const imc::Message& m = **decoded;
    const std::vector<std::uint8_t> little = encoded(m, imc::ByteOrder::little);
    const std::vector<std::uint8_t> big = encoded(m, imc::ByteOrder::big);
    for (const auto* bytes : {&little, &big}) {
      auto again = imc::decode(*bytes, options);
      if (!again) broken("an encoded message does not decode", m);
      if (encoded(**again, imc::ByteOrder::little) != little) {
        broken("encode, decode, encode changes the bytes", m);
      }
    }
    if (previous && previous->message_id() == m.message_id()) {
      if (imc::decode(packet, *previous, options))
        broken("decoding into a reused message fails", m);
      if (encoded(*previous, imc::ByteOrder::little) != little) {
        broken("decoding into a reused message differs", m);
      }
    }
    // (JSON writes every NaN as the quiet NaN: compare JSON, not bytes)
    const std::string json = imc::json::to_json(m);
    auto back = imc::json::from_json(json);
    if (!back) broken("canonical JSON does not read back", m);
    if (imc::json::to_json(**back) != json) broken("canonical JSON reads back differently", m);
    if (!next) next = std::move(*decoded);
  }
  if (next) previous = std::move(next);
}

/// `payload` behind a header of message `id`, and its CRC, in the byte order
/// the host's is swapped to when `swap`.
std::vector<std::uint8_t> frame(std::uint16_t id, const std::uint8_t* payload, std::size_t size,
                                bool swap) {
  std::vector<std::uint8_t> p(imc::header_size + size + imc::footer_size, 0);
  imc::detail::store(p.data(), swap, imc::sync_number);
  imc::detail::store(p.data() + 2, swap, id);
  imc::detail::store(p.data() + 4, swap, static_cast<std::uint16_t>(size));
  if (size != 0) std::memcpy(p.data() + imc::header_size, payload, size);
  imc::detail::store(p.data() + imc::header_size + size, swap,
                     imc::crc16(p.data(), imc::header_size + size));
  return p;
}

/// `data` as a packet whose CRC is right for the size in its header, or
/// nothing when it has no such header or is too short for that size.
bool with_good_crc(const std::uint8_t* data, std::size_t size, std::vector<std::uint8_t>& out) {
  if (size < imc::header_size + imc::footer_size) return false;
  std::uint16_t sync = 0;
  imc::detail::load(data, false, sync);
  const bool swap = sync != imc::sync_number;
  if (swap && sync != imc::detail::byteswap(imc::sync_number)) return false;
  std::uint16_t payload = 0;
  imc::detail::load(data + 4, swap, payload);
  const std::size_t end = imc::header_size + payload;
  if (end + imc::footer_size > size) return false;
  out.assign(data, data + size);
  imc::detail::store(out.data() + end, swap, imc::crc16(data, end));
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::unique_ptr<imc::Message> previous;
  check(std::vector<std::uint8_t>(data, data + size), previous);
  std::vector<std::uint8_t> packet;
  if (with_good_crc(data, size, packet)) check(packet, previous);
  if (size >= 2 && size - 2 <= imc::max_packet_size - imc::header_size - imc::footer_size) {
    const auto id = static_cast<std::uint16_t>(data[0] | (data[1] << 8));
    // the other byte order first: the host's is then decoded into its
    // message, whose values (the same bytes swapped) and sizes differ
    check(frame(id, data + 2, size - 2, true), previous);
    check(frame(id, data + 2, size - 2, false), previous);
  }
  return 0;
}
