// The JSON reader and writer, and canonical JSON for messages through the
// field visitors every message type implements.
#include "imc/json.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <type_traits>

namespace imc::json {

const Value* Value::find(std::string_view key) const noexcept {
  for (const Member& m : members_) {
    if (m.key == key) return &m.value;
  }
  return nullptr;
}

// --- reader -----------------------------------------------------------------

class Parser {
 public:
  explicit Parser(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {}

  bool document(Value& v) {
    skip_space();
    if (!value(v, 0)) return false;
    skip_space();
    return p_ == end_;
  }

 private:
  static constexpr unsigned max_nesting = 512;

  void skip_space() noexcept {
    while (p_ != end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r'))
      ++p_;
  }

  bool literal(std::string_view word) noexcept {
    if (static_cast<std::size_t>(end_ - p_) < word.size()) return false;
    if (std::string_view(p_, word.size()) != word) return false;
    p_ += word.size();
    return true;
  }

  bool value(Value& v, unsigned depth) {
    if (p_ == end_) return false;
    switch (*p_) {
      case 'n':
        v.kind_ = Value::Kind::null;
        return literal("null");
      case 't':
        v.kind_ = Value::Kind::boolean;
        v.boolean_ = true;
        return literal("true");
      case 'f':
        v.kind_ = Value::Kind::boolean;
        v.boolean_ = false;
        return literal("false");
      case '"':
        v.kind_ = Value::Kind::string;
        return string(v.text_);
      case '[':
        v.kind_ = Value::Kind::array;
        return depth < max_nesting && array(v, depth + 1);
      case '{':
        v.kind_ = Value::Kind::object;
        return depth < max_nesting && object(v, depth + 1);
      default:
        v.kind_ = Value::Kind::number;
        return number(v.text_);
    }
  }

  bool array(Value& v, unsigned depth) {
    ++p_;
    skip_space();
    if (p_ != end_ && *p_ == ']') {
      ++p_;
      return true;
    }
    for (;;) {
      skip_space();
      v.items_.emplace_back();
      if (!value(v.items_.back(), depth)) return false;
      skip_space();
      if (p_ == end_) return false;
      if (*p_ == ',') {
        ++p_;
        continue;
      }
      if (*p_ != ']') return false;
      ++p_;
      return true;
    }
  }

  bool object(Value& v, unsigned depth) {
    ++p_;
    skip_space();
    if (p_ != end_ && *p_ == '}') {
      ++p_;
      return true;
    }
    for (;;) {
      skip_space();
      if (p_ == end_ || *p_ != '"') return false;
      Value::Member m;
      if (!string(m.key)) return false;
      if (v.find(m.key) != nullptr) return false;  // duplicate key
      skip_space();
      if (p_ == end_ || *p_ != ':') return false;
      ++p_;
      skip_space();
      if (!value(m.value, depth)) return false;
      v.members_.push_back(std::move(m));
      skip_space();
      if (p_ == end_) return false;
      if (*p_ == ',') {
        ++p_;
        continue;
      }
      if (*p_ != '}') return false;
      ++p_;
      return true;
    }
  }

  static bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

  bool digits() noexcept {
    const char* start = p_;
    while (p_ != end_ && is_digit(*p_))
      ++p_;
    return p_ != start;
  }

  bool number(std::string& out) {
    const char* start = p_;
    if (p_ != end_ && *p_ == '-') ++p_;
    if (p_ == end_) return false;
    if (*p_ == '0') {
      ++p_;
    } else if (!digits()) {
      return false;
    }
    if (p_ != end_ && *p_ == '.') {
      ++p_;
      if (!digits()) return false;
    }
    if (p_ != end_ && (*p_ == 'e' || *p_ == 'E')) {
      ++p_;
      if (p_ != end_ && (*p_ == '+' || *p_ == '-')) ++p_;
      if (!digits()) return false;
    }
    out.assign(start, p_);
    return true;
  }

  static int hex_digit(char c) noexcept {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  }

  bool hex4(unsigned& out) noexcept {
    if (end_ - p_ < 4) return false;
    out = 0;
    for (int i = 0; i < 4; ++i) {
      const int d = hex_digit(*p_++);
      if (d < 0) return false;
      out = out * 16 + static_cast<unsigned>(d);
    }
    return true;
  }

  static void put_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  /// One UTF-8 sequence, checked (no overlong forms, surrogates or values past U+10FFFF).
  bool utf8(std::string& out) {
    const auto b0 = static_cast<unsigned char>(*p_);
    int len;
    unsigned cp;
    if (b0 >= 0xC2 && b0 <= 0xDF) {
      len = 2;
      cp = b0 & 0x1Fu;
    } else if (b0 >= 0xE0 && b0 <= 0xEF) {
      len = 3;
      cp = b0 & 0x0Fu;
    } else if (b0 >= 0xF0 && b0 <= 0xF4) {
      len = 4;
      cp = b0 & 0x07u;
    } else {
      return false;
    }
    if (end_ - p_ < len) return false;
    for (int i = 1; i < len; ++i) {
      const auto b = static_cast<unsigned char>(p_[i]);
      if ((b & 0xC0u) != 0x80u) return false;
      cp = (cp << 6) | (b & 0x3Fu);
    }
    if ((len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF))) return false;
    if (cp >= 0xD800 && cp <= 0xDFFF) return false;
    out.append(p_, static_cast<std::size_t>(len));
    p_ += len;
    return true;
  }

  bool string(std::string& out) {
    ++p_;  // the opening quote
    for (;;) {
      if (p_ == end_) return false;
      const auto c = static_cast<unsigned char>(*p_);
      if (c == '"') {
        ++p_;
        return true;
      }
      if (c < 0x20) return false;
      if (c >= 0x80) {
        if (!utf8(out)) return false;
        continue;
      }
      if (c != '\\') {
        out += static_cast<char>(c);
        ++p_;
        continue;
      }
      ++p_;
      if (p_ == end_) return false;
      const char e = *p_++;
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          unsigned cp;
          if (!hex4(cp)) return false;
          if (cp >= 0xDC00 && cp <= 0xDFFF) return false;
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            unsigned low;
            if (end_ - p_ < 2 || p_[0] != '\\' || p_[1] != 'u') return false;
            p_ += 2;
            if (!hex4(low) || low < 0xDC00 || low > 0xDFFF) return false;
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          put_utf8(out, cp);
          break;
        }
        default:
          return false;
      }
    }
  }

  const char* p_;
  const char* end_;
};

Result<Value> parse(std::string_view text) {
  Value v;
  Parser parser(text);
  if (!parser.document(v)) return Error(Errc::bad_value, "malformed JSON");
  return v;
}

// --- writer -----------------------------------------------------------------

namespace {

constexpr char hex_digits[] = "0123456789abcdef";

void write_code_point_escape(std::string& out, unsigned c) {
  out += "\\u";
  out += hex_digits[(c >> 12) & 0xF];
  out += hex_digits[(c >> 8) & 0xF];
  out += hex_digits[(c >> 4) & 0xF];
  out += hex_digits[c & 0xF];
}

/// A code point past U+FFFF as its UTF-16 surrogate pair, each escaped.
void write_escape(std::string& out, unsigned c) {
  if (c > 0xFFFF) {
    c -= 0x10000;
    write_code_point_escape(out, 0xD800 | (c >> 10));
    write_code_point_escape(out, 0xDC00 | (c & 0x3FF));
  } else {
    write_code_point_escape(out, c);
  }
}

void write_ascii_char(std::string& out, unsigned char c) {
  switch (c) {
    case '"':
      out += "\\\"";
      break;
    case '\\':
      out += "\\\\";
      break;
    case '\n':
      out += "\\n";
      break;
    case '\r':
      out += "\\r";
      break;
    case '\t':
      out += "\\t";
      break;
    case '\b':
      out += "\\b";
      break;
    case '\f':
      out += "\\f";
      break;
    default:
      if (c < 0x20 || c == 0x7F) {
        write_code_point_escape(out, c);
      } else {
        out += static_cast<char>(c);
      }
  }
}

template <class T>
void write_integer(std::string& out, T value) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, r.ptr);
}

}  // namespace

void write_string(std::string& out, std::string_view utf8) {
  // Every code point past U+007E escaped (the canonical text); a byte that does
  // not start a well-formed UTF-8 sequence is taken as the code point of its value.
  out += '"';
  const std::size_t n = utf8.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(utf8[i]);
    if (c < 0x80) {
      write_ascii_char(out, c);
      continue;
    }
    const std::size_t len = c >= 0xF0   ? std::size_t{4}
                            : c >= 0xE0 ? std::size_t{3}
                            : c >= 0xC0 ? std::size_t{2}
                                        : std::size_t{1};
    unsigned cp = len == 4 ? c & 0x07u : len == 3 ? c & 0x0Fu : c & 0x1Fu;
    bool ok = len > 1 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) {
      const auto cc = static_cast<unsigned char>(utf8[i + k]);
      ok = (cc & 0xC0) == 0x80;
      cp = (cp << 6) | (cc & 0x3Fu);
    }
    if (ok) {
      write_escape(out, cp);
      i += len - 1;
    } else {
      write_escape(out, c);
    }
  }
  out += '"';
}

void write_latin1(std::string& out, std::string_view bytes) {
  out += '"';
  for (char ch : bytes) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x80) {
      write_code_point_escape(out, c);
    } else {
      write_ascii_char(out, c);
    }
  }
  out += '"';
}

void write_number(std::string& out, double value) {
  if (std::isnan(value)) {
    out += "\"NaN\"";
    return;
  }
  if (std::isinf(value)) {
    out += value < 0 ? "\"-Infinity\"" : "\"Infinity\"";
    return;
  }
  // The shortest digits that read back to the value, laid out as Python's repr
  // does (the canonical text): positional for decimal exponents -4 to 15, else
  // d.ddde+XX; always with a '.' or an exponent, so -0.0 stays -0.0.
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::scientific);
  std::string_view sci(buf, static_cast<std::size_t>(r.ptr - buf));
  const std::size_t e_at = sci.find('e');
  std::string_view mantissa = sci.substr(0, e_at);
  int exp = 0;
  std::from_chars(sci.data() + e_at + 1 + (sci[e_at + 1] == '+' ? 1 : 0), sci.data() + sci.size(),
                  exp);
  if (!mantissa.empty() && mantissa.front() == '-') {
    out += '-';
    mantissa.remove_prefix(1);
  }
  std::string digits;
  for (char c : mantissa) {
    if (c != '.') digits += c;
  }
  const int point = exp + 1;  // value = 0.DIGITS * 10^point
  const int n = static_cast<int>(digits.size());
  if (point > -4 && point <= 16) {
    if (point <= 0) {
      out += "0.";
      out.append(static_cast<std::size_t>(-point), '0');
      out += digits;
    } else if (point < n) {
      out.append(digits, 0, static_cast<std::size_t>(point));
      out += '.';
      out.append(digits, static_cast<std::size_t>(point), std::string::npos);
    } else {
      out += digits;
      out.append(static_cast<std::size_t>(point - n), '0');
      out += ".0";
    }
  } else {
    out += digits[0];
    if (n > 1) {
      out += '.';
      out.append(digits, 1, std::string::npos);
    }
    const int e = point - 1;
    out += e < 0 ? "e-" : "e+";
    const int mag = e < 0 ? -e : e;
    if (mag < 10) out += '0';
    out += std::to_string(mag);
  }
}

void write_number(std::string& out, float value) {
  // The float's exact value, written as the shortest double that is that value,
  // reads back to the same float as a double and as a float.
  write_number(out, static_cast<double>(value));
}

void write_hex(std::string& out, const std::uint8_t* data, std::size_t size) {
  out.reserve(out.size() + 2 * size);
  for (std::size_t i = 0; i < size; ++i) {
    out += hex_digits[data[i] >> 4];
    out += hex_digits[data[i] & 0xF];
  }
}

bool read_hex(std::string_view hex, std::vector<std::uint8_t>& out) {
  if (hex.size() % 2 != 0) return false;
  out.clear();
  out.reserve(hex.size() / 2);
  auto digit = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < hex.size(); i += 2) {
    const int hi = digit(hex[i]);
    const int lo = digit(hex[i + 1]);
    if (hi < 0 || lo < 0) return false;
    out.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
  }
  return true;
}

// --- messages to JSON -------------------------------------------------------

namespace {

void write_inline(std::string& out, const Message* m);

class FieldWriter final : public FieldVisitor {
 public:
  explicit FieldWriter(std::string& out) : out_(out) {}

  bool field(const char* name, std::int8_t& v) override { return integer(name, v); }
  bool field(const char* name, std::uint8_t& v) override { return integer(name, v); }
  bool field(const char* name, std::int16_t& v) override { return integer(name, v); }
  bool field(const char* name, std::uint16_t& v) override { return integer(name, v); }
  bool field(const char* name, std::int32_t& v) override { return integer(name, v); }
  bool field(const char* name, std::uint32_t& v) override { return integer(name, v); }
  bool field(const char* name, std::int64_t& v) override { return integer(name, v); }
  bool field(const char* name, float& v) override {
    key(name);
    write_number(out_, v);
    return true;
  }
  bool field(const char* name, double& v) override {
    key(name);
    write_number(out_, v);
    return true;
  }
  bool field(const char* name, std::string& v) override {
    key(name);
    write_latin1(out_, v);
    return true;
  }
  bool field(const char* name, std::vector<std::uint8_t>& v) override {
    key(name);
    out_ += '"';
    write_hex(out_, v.data(), v.size());
    out_ += '"';
    return true;
  }
  bool field(const char* name, InlineRef v) override {
    key(name);
    write_inline(out_, v.handle.get());
    return true;
  }
  bool field(const char* name, ListRef& v) override {
    key(name);
    out_ += '[';
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i != 0) out_ += ',';
      write_inline(out_, v.get(i));
    }
    out_ += ']';
    return true;
  }

 private:
  void key(const char* name) {
    if (!first_) out_ += ',';
    first_ = false;
    write_string(out_, name);
    out_ += ':';
  }
  template <class T>
  bool integer(const char* name, T v) {
    key(name);
    write_integer(out_, v);
    return true;
  }

  std::string& out_;
  bool first_ = true;
};

void write_fields(std::string& out, const Message& m) {
  out += "\"fields\":{";
  FieldWriter w(out);
  // The writer only reads the fields; visit_fields serves readers and writers.
  const_cast<Message&>(m).visit_fields(w);
  out += '}';
}

void write_inline(std::string& out, const Message* m) {
  if (m == nullptr) {
    out += "null";
    return;
  }
  out += "{\"abbrev\":";
  write_string(out, m->message_abbrev());
  out += ',';
  write_fields(out, *m);
  out += '}';
}

}  // namespace

void write_message(std::string& out, const Message& m) {
  const Header& h = m.header;
  out += "{\"abbrev\":";
  write_string(out, m.message_abbrev());
  out += ",\"timestamp\":";
  write_number(out, h.timestamp);
  out += ",\"src\":";
  write_integer(out, h.src);
  out += ",\"src_ent\":";
  write_integer(out, h.src_ent);
  out += ",\"dst\":";
  write_integer(out, h.dst);
  out += ",\"dst_ent\":";
  write_integer(out, h.dst_ent);
  out += ',';
  write_fields(out, m);
  if (!m.extra.empty()) {
    out += ",\"extra\":\"";
    write_hex(out, m.extra.data(), m.extra.size());
    out += '"';
  }
  out += '}';
}

std::string to_json(const Message& message) {
  std::string out;
  write_message(out, message);
  return out;
}

// --- messages from JSON -----------------------------------------------------

namespace {

Error read_integer_text(const Value& v, std::int64_t& out, bool& negative, std::uint64_t& uout,
                        const char* where) {
  if (!v.is_number()) return {Errc::bad_value, where};
  const std::string& t = v.text();
  if (t.find_first_of(".eE") != std::string::npos) return {Errc::bad_value, where};
  negative = !t.empty() && t[0] == '-';
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (negative) {
    auto r = std::from_chars(b, e, out);
    if (r.ec != std::errc() || r.ptr != e) return {Errc::out_of_range, where};
  } else {
    auto r = std::from_chars(b, e, uout);
    if (r.ec != std::errc() || r.ptr != e) return {Errc::out_of_range, where};
  }
  return {};
}

/// Reads a JSON integer into T, checking T's range.
template <class T>
Error read_integer(const Value& v, T& out, const char* where) {
  std::int64_t s = 0;
  std::uint64_t u = 0;
  bool negative = false;
  if (Error e = read_integer_text(v, s, negative, u, where)) return e;
  if (negative) {
    if (s < static_cast<std::int64_t>(std::numeric_limits<T>::min())) {
      return {Errc::out_of_range, where};
    }
    out = static_cast<T>(s);
  } else {
    if (u > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) {
      return {Errc::out_of_range, where};
    }
    out = static_cast<T>(u);
  }
  return {};
}

/// Reads a JSON number (or "NaN", "Infinity", "-Infinity") into a float or double,
/// rounding the decimal once, straight to that width.
template <class T>
Error read_float(const Value& v, T& out, const char* where) {
  if (v.is_string()) {
    const std::string& s = v.text();
    if (s == "NaN") {
      out = std::numeric_limits<T>::quiet_NaN();
    } else if (s == "Infinity") {
      out = std::numeric_limits<T>::infinity();
    } else if (s == "-Infinity") {
      out = -std::numeric_limits<T>::infinity();
    } else {
      return {Errc::bad_value, where};
    }
    return {};
  }
  if (!v.is_number()) return {Errc::bad_value, where};
  // The text is a checked JSON number, which strtod/strtof read in the "C" locale.
  if constexpr (std::is_same_v<T, float>) {
    out = std::strtof(v.text().c_str(), nullptr);
  } else {
    out = std::strtod(v.text().c_str(), nullptr);
  }
  if (std::isinf(out)) return {Errc::out_of_range, where};
  return {};
}

/// A plaintext from JSON: every code point must be U+0000..U+00FF.
bool latin1_bytes(const std::string& utf8, std::string& out) {
  out.clear();
  out.reserve(utf8.size());
  for (std::size_t i = 0; i < utf8.size(); ++i) {
    const auto c = static_cast<unsigned char>(utf8[i]);
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if ((c == 0xC2 || c == 0xC3) && i + 1 < utf8.size()) {
      const auto next = static_cast<unsigned char>(utf8[++i]);
      out += static_cast<char>(((c & 0x03u) << 6) | (next & 0x3Fu));
    } else {
      return false;
    }
  }
  return true;
}

Error read_inline(const Value& v, bool (*allows)(std::uint16_t) noexcept,
                  std::unique_ptr<Message>& out, unsigned depth, unsigned max_depth,
                  const char* where);

class FieldReader final : public FieldVisitor {
 public:
  FieldReader(const Value* fields, unsigned depth, unsigned max_depth)
      : fields_(fields), depth_(depth), max_depth_(max_depth) {}

  const Error& error() const noexcept { return error_; }
  std::size_t used() const noexcept { return used_; }

  bool field(const char* name, std::int8_t& v) override { return integer(name, v); }
  bool field(const char* name, std::uint8_t& v) override { return integer(name, v); }
  bool field(const char* name, std::int16_t& v) override { return integer(name, v); }
  bool field(const char* name, std::uint16_t& v) override { return integer(name, v); }
  bool field(const char* name, std::int32_t& v) override { return integer(name, v); }
  bool field(const char* name, std::uint32_t& v) override { return integer(name, v); }
  bool field(const char* name, std::int64_t& v) override { return integer(name, v); }
  bool field(const char* name, float& v) override { return floating(name, v); }
  bool field(const char* name, double& v) override { return floating(name, v); }
  bool field(const char* name, std::string& v) override {
    const Value* j = find(name);
    if (j == nullptr) return missing(v);
    if (!j->is_string() || !latin1_bytes(j->text(), v)) return fail({Errc::bad_value, name});
    return true;
  }
  bool field(const char* name, std::vector<std::uint8_t>& v) override {
    const Value* j = find(name);
    if (j == nullptr) return missing(v);
    if (!j->is_string() || !read_hex(j->text(), v)) return fail({Errc::bad_value, name});
    return true;
  }
  bool field(const char* name, InlineRef v) override {
    const Value* j = find(name);
    if (j == nullptr) {
      v.set(nullptr);
      return true;
    }
    std::unique_ptr<Message> m;
    if (Error e = read_inline(*j, v.allows, m, depth_ + 1, max_depth_, name)) return fail(e);
    v.set(std::move(m));
    return true;
  }
  bool field(const char* name, ListRef& v) override {
    const Value* j = find(name);
    if (j == nullptr) {
      v.resize(0);
      return true;
    }
    if (!j->is_array()) return fail({Errc::bad_value, name});
    v.resize(j->items().size());
    std::size_t i = 0;
    for (const Value& item : j->items()) {
      std::unique_ptr<Message> m;
      if (Error e = read_inline(item, nullptr, m, depth_ + 1, max_depth_, name)) return fail(e);
      if (m && !v.allows(m->message_id())) return fail({Errc::bad_inline, name});
      v.set(i++, std::move(m));
    }
    return true;
  }

 private:
  const Value* find(const char* name) noexcept {
    if (fields_ == nullptr) return nullptr;
    const Value* j = fields_->find(name);
    if (j != nullptr) ++used_;
    return j;
  }
  /// A field the JSON leaves out is 0, empty or null, as in DUNE (not the spec's value).
  template <class T>
  static bool missing(T& v) {
    v = T{};
    return true;
  }
  bool fail(Error e) noexcept {
    error_ = e;
    return false;
  }
  template <class T>
  bool integer(const char* name, T& v) {
    const Value* j = find(name);
    if (j == nullptr) return missing(v);
    if (Error e = read_integer(*j, v, name)) return fail(e);
    return true;
  }
  template <class T>
  bool floating(const char* name, T& v) {
    const Value* j = find(name);
    if (j == nullptr) return missing(v);
    if (Error e = read_float(*j, v, name)) return fail(e);
    return true;
  }

  const Value* fields_;
  unsigned depth_;
  unsigned max_depth_;
  std::size_t used_ = 0;
  Error error_{};
};

Error read_fields(const Value* fields, Message& m, unsigned depth, unsigned max_depth) {
  if (fields != nullptr && !fields->is_object()) return {Errc::bad_value, "fields"};
  FieldReader reader(fields, depth, max_depth);
  if (!m.visit_fields(reader)) return reader.error();
  if (fields != nullptr && reader.used() != fields->members().size()) {
    return {Errc::bad_value, "unknown field key"};
  }
  return {};
}

Error read_inline(const Value& v, bool (*allows)(std::uint16_t) noexcept,
                  std::unique_ptr<Message>& out, unsigned depth, unsigned max_depth,
                  const char* where) {
  if (v.is_null()) return {};
  if (!v.is_object()) return {Errc::bad_value, where};
  const Value* abbrev = nullptr;
  const Value* fields = nullptr;
  for (const Value::Member& m : v.members()) {
    if (m.key == "abbrev") {
      abbrev = &m.value;
    } else if (m.key == "fields") {
      fields = &m.value;
    } else {
      return {Errc::bad_value, "unknown key in an inline message"};
    }
  }
  if (abbrev == nullptr || !abbrev->is_string()) return {Errc::bad_value, where};
  out = make_message(abbrev->text());
  if (!out || (allows != nullptr && !allows(out->message_id()))) {
    return {Errc::bad_inline, where};
  }
  if (depth > max_depth) return {Errc::too_deep, where};
  return read_fields(fields, *out, depth, max_depth);
}

}  // namespace

Result<std::unique_ptr<Message>> from_value(const Value& v, unsigned max_depth) {
  if (!v.is_object()) return Error(Errc::bad_value, "a message is a JSON object");
  const Value* abbrev = v.find("abbrev");
  if (abbrev == nullptr || !abbrev->is_string()) return Error(Errc::bad_value, "abbrev");
  std::unique_ptr<Message> m = make_message(abbrev->text());
  if (!m) return Error(Errc::unknown_message, "abbrev not in the spec");
  const Value* fields = nullptr;
  Header& h = m->header;
  for (const Value::Member& member : v.members()) {
    const std::string& k = member.key;
    const Value& j = member.value;
    Error e;
    if (k == "abbrev") {
      continue;
    } else if (k == "timestamp") {
      e = read_float(j, h.timestamp, "timestamp");
    } else if (k == "src") {
      e = read_integer(j, h.src, "src");
    } else if (k == "src_ent") {
      e = read_integer(j, h.src_ent, "src_ent");
    } else if (k == "dst") {
      e = read_integer(j, h.dst, "dst");
    } else if (k == "dst_ent") {
      e = read_integer(j, h.dst_ent, "dst_ent");
    } else if (k == "fields") {
      fields = &j;
    } else if (k == "extra") {
      if (!j.is_string() || !read_hex(j.text(), m->extra)) e = Error(Errc::bad_value, "extra");
    } else {
      e = Error(Errc::bad_value, "unknown key in a message");
    }
    if (e) return e;
  }
  if (Error e = read_fields(fields, *m, 1, max_depth)) return e;  // the top level is depth 1
  return m;
}

Result<std::unique_ptr<Message>> from_json(std::string_view text, unsigned max_depth) {
  Result<Value> v = parse(text);
  if (!v) return v.error();
  return from_value(*v, max_depth);
}

}  // namespace imc::json
