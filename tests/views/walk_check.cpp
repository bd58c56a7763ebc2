// imc::view::walk against imc::decode, for tests/test_views.py. Reads lines
// "STRICT MAX_DEPTH HEX" (STRICT 0 or 1; HEX "-" for no bytes) on stdin and writes one line for
// each: the error kind both give ("ok" when both decode it), or a line
// starting "MISMATCH" when walk and decode differ: in whether they fail or in
// the error kind, or, on success, in the events walk gives against the ones
// built from the owning message decode gives (its fields recursed, floats
// by their bits), or in the header, id, extra bytes or byte order.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "imc/imc.hpp"
#include "imc/views.hpp"

namespace {

void put_hex(std::string& out, const void* data, std::size_t n) {
  static const char digits[] = "0123456789abcdef";
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    out += digits[p[i] >> 4];
    out += digits[p[i] & 15];
  }
}

/// A number as its type (signedness and size) and value; a float by its bits.
template <class T>
void put_number(std::string& out, T v) {
  if constexpr (std::is_floating_point_v<T>) {
    out += sizeof v == 4 ? "f:" : "d:";
    put_hex(out, &v, sizeof v);
  } else {
    out += std::is_signed_v<T> ? 'i' : 'u';
    out += std::to_string(sizeof v);
    out += ':';
    out += std::is_signed_v<T> ? std::to_string(static_cast<long long>(v))
                               : std::to_string(static_cast<unsigned long long>(v));
  }
}

void put_event(std::string& out, const char* name, const std::string& what) {
  out += name;
  out += '=';
  out += what;
  out += "; ";
}

/// The events walk should give, from an owning message.
class Expected final : public imc::FieldVisitor {
 public:
  explicit Expected(std::string& out) : out_(out) {}
  void message(const char* name, imc::Message* m) {
    if (m == nullptr) {
      put_event(out_, name, "null");
      return;
    }
    put_event(out_, name, "enter " + std::to_string(m->message_id()));
    m->visit_fields(*this);
    put_event(out_, name, "leave " + std::to_string(m->message_id()));
  }
  bool field(const char* n, std::int8_t& v) override { return number(n, v); }
  bool field(const char* n, std::uint8_t& v) override { return number(n, v); }
  bool field(const char* n, std::int16_t& v) override { return number(n, v); }
  bool field(const char* n, std::uint16_t& v) override { return number(n, v); }
  bool field(const char* n, std::int32_t& v) override { return number(n, v); }
  bool field(const char* n, std::uint32_t& v) override { return number(n, v); }
  bool field(const char* n, std::int64_t& v) override { return number(n, v); }
  bool field(const char* n, float& v) override { return number(n, v); }
  bool field(const char* n, double& v) override { return number(n, v); }
  bool field(const char* n, std::string& v) override {
    std::string s = "text:";
    put_hex(s, v.data(), v.size());
    put_event(out_, n, s);
    return true;
  }
  bool field(const char* n, std::vector<std::uint8_t>& v) override {
    std::string s = "bytes:";
    put_hex(s, v.data(), v.size());
    put_event(out_, n, s);
    return true;
  }
  bool field(const char* n, imc::InlineRef v) override {
    message(n, v.handle.get());
    return true;
  }
  bool field(const char* n, imc::ListRef& v) override {
    put_event(out_, n, "list " + std::to_string(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i)
      message(n, v.get(i));
    put_event(out_, n, "end");
    return true;
  }

 private:
  template <class T>
  bool number(const char* n, T v) {
    std::string s;
    put_number(s, v);
    put_event(out_, n, s);
    return true;
  }
  std::string& out_;
};

/// The events walk gives, written as Expected writes them.
struct Walked {
  std::string& out;
  template <class T>
  void operator()(const char* n, const T& v) {
    namespace view = imc::view;
    std::string s;
    if constexpr (std::is_same_v<T, view::Enter>) {
      s = "enter " + std::to_string(v.id);
    } else if constexpr (std::is_same_v<T, view::Leave>) {
      s = "leave " + std::to_string(v.id);
    } else if constexpr (std::is_same_v<T, view::Null>) {
      s = "null";
    } else if constexpr (std::is_same_v<T, view::ListBegin>) {
      s = "list " + std::to_string(v.size);
    } else if constexpr (std::is_same_v<T, view::ListEnd>) {
      s = "end";
    } else if constexpr (std::is_same_v<T, std::string_view>) {
      s = "text:";
      put_hex(s, v.data(), v.size());
    } else if constexpr (std::is_same_v<T, imc::ByteView>) {
      s = "bytes:";
      put_hex(s, v.data(), v.size());
    } else if constexpr (std::is_enum_v<T>) {
      put_number(s, static_cast<std::underlying_type_t<T>>(v));
    } else {
      static_assert(std::is_arithmetic_v<T>);
      put_number(s, v);
    }
    put_event(out, n, s);
  }
};

/// Hex digits, or "-" for no bytes.
bool read_hex(const std::string& text, std::vector<std::uint8_t>& out) {
  out.clear();
  if (text == "-") return true;
  if (text.size() % 2 != 0) return false;
  for (std::size_t i = 0; i < text.size(); i += 2) {
    unsigned byte = 0;
    if (std::sscanf(text.c_str() + i, "%2x", &byte) != 1) return false;
    out.push_back(static_cast<std::uint8_t>(byte));
  }
  return true;
}

std::string check(const std::vector<std::uint8_t>& bytes, const imc::DecodeOptions& options) {
  std::string events;
  auto walked = imc::view::walk(bytes, Walked{events}, options);
  auto decoded = imc::decode(bytes, options);
  if (walked.error().code != decoded.error().code) {
    return std::string("MISMATCH decode ") + imc::error_name(decoded.error().code).data() +
           ", walk " + imc::error_name(walked.error().code).data();
  }
  if (!decoded) return imc::error_name(decoded.error().code).data();
  imc::Message& m = **decoded;
  std::string expected;
  Expected(expected).message("", &m);
  if (events != expected) return "MISMATCH events: " + events + " against: " + expected;
  const imc::Header& h = walked->header;
  // the timestamp by its bits (it may be a NaN)
  if (walked->id != m.message_id() || std::memcmp(&h.timestamp, &m.header.timestamp, 8) != 0 ||
      h.src != m.header.src || h.src_ent != m.header.src_ent || h.dst != m.header.dst ||
      h.dst_ent != m.header.dst_ent) {
    return "MISMATCH header or id";
  }
  if (std::vector<std::uint8_t>(walked->extra.begin(), walked->extra.end()) != m.extra)
    return "MISMATCH extra";
  const bool big = bytes[0] == 0xFE;  // the sync number 0xFE54 written big-endian
  if (walked->swapped != (big == (imc::host_byte_order() == imc::ByteOrder::little)))
    return "MISMATCH swapped";
  return "ok";
}

}  // namespace

int main() {
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    int strict = 0;
    unsigned depth = 0;
    std::string hex;
    std::vector<std::uint8_t> bytes;
    in >> strict >> depth >> hex;
    if (!in || !read_hex(hex, bytes)) {
      std::cout << "MISMATCH bad line: " << line << std::endl;
      continue;
    }
    imc::DecodeOptions options;
    options.strict = strict != 0;
    options.max_depth = depth;
    std::cout << check(bytes, options) << "\n";
  }
  return 0;
}
