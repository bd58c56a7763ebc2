// Canonical JSON of IMC messages (optional: include it only where JSON is needed),
// with the small JSON reader and writer it is built on.
//
// {"abbrev":"TrexObservation","timestamp":1.5,"src":4660,"src_ent":5,"dst":22136,
//  "dst_ent":7,"fields":{"timeline":"t",...},"extra":"a1b2"}
//
// Integers (enumerations and bitfields too) are JSON integers; fp32/fp64 are
// numbers that read back to the same bits ("NaN", "Infinity", "-Infinity" as
// strings, -0.0 kept); rawdata is lowercase hex; plaintext is a string of the
// bytes read as Latin-1. Inline messages are {"abbrev":...,"fields":{...}} or null.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "imc/error.hpp"
#include "imc/message.hpp"

namespace imc::json {

/// A parsed JSON value. Numbers keep their text, so no precision is lost
/// before the field they are read into says what width they have.
class Value {
 public:
  enum class Kind : unsigned char { null, boolean, number, string, array, object };
  struct Member;

  Kind kind() const noexcept { return kind_; }
  bool is_null() const noexcept { return kind_ == Kind::null; }
  bool is_bool() const noexcept { return kind_ == Kind::boolean; }
  bool is_number() const noexcept { return kind_ == Kind::number; }
  bool is_string() const noexcept { return kind_ == Kind::string; }
  bool is_array() const noexcept { return kind_ == Kind::array; }
  bool is_object() const noexcept { return kind_ == Kind::object; }

  bool boolean() const noexcept { return boolean_; }
  /// A number's literal text, or a string's content in UTF-8.
  const std::string& text() const noexcept { return text_; }
  const std::vector<Value>& items() const noexcept { return items_; }
  const std::vector<Member>& members() const noexcept { return members_; }
  /// The member of an object with that key, or null.
  const Value* find(std::string_view key) const noexcept;

 private:
  friend class Parser;
  Kind kind_ = Kind::null;
  bool boolean_ = false;
  std::string text_;
  std::vector<Value> items_;
  std::vector<Member> members_;
};

struct Value::Member {
  std::string key;
  Value value;
};

/// Parses one JSON text (RFC 8259, UTF-8; duplicate keys refused): bad_value when malformed.
Result<Value> parse(std::string_view text);

/// Appends `utf8` as a JSON string literal.
void write_string(std::string& out, std::string_view utf8);
/// Appends bytes as a JSON string of the code points U+0000..U+00FF (Latin-1).
void write_latin1(std::string& out, std::string_view bytes);
/// Appends a number that reads back to the same double or float.
void write_number(std::string& out, double value);
void write_number(std::string& out, float value);
/// Appends bytes as lowercase hex digits.
void write_hex(std::string& out, const std::uint8_t* data, std::size_t size);
/// Reads hex digits into bytes; false when not an even count of hex digits.
bool read_hex(std::string_view hex, std::vector<std::uint8_t>& out);

/// The canonical JSON of a message, with its header.
std::string to_json(const Message& message);
void write_message(std::string& out, const Message& message);

/// A message from its canonical JSON; missing header values and fields take
/// their defaults. Errors: bad_value (malformed, wrong type, unknown key),
/// unknown_message, out_of_range, bad_inline, too_deep.
Result<std::unique_ptr<Message>> from_json(std::string_view text,
                                           unsigned max_depth = default_max_depth);
Result<std::unique_ptr<Message>> from_value(const Value& value,
                                            unsigned max_depth = default_max_depth);

}  // namespace imc::json
