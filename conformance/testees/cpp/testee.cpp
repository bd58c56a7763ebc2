// The cpp conformance testee: one JSON request per line on stdin, one JSON
// reply per line on stdout (see ../shared/ARCHITECTURE.md).
//   {"op":"info"}
//   {"op":"describe"}
//   {"op":"decode","hex":"54fe...","strict":false}
//   {"op":"encode","message":M,"byte_order":"little"}
//   {"op":"frame","hex":"...","chunk":N}   (imc::framing::Framer, N bytes at a time)
// Every line gets a reply; a line that is not a request is a bad_value reply.
// Each packet that decodes is also decoded into a message kept from the last
// packet of the same id (storage reused); a difference is a bad_value reply.
#include <algorithm>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "imc/imc.hpp"
#include "imc/json.hpp"
#include "imc/spec.hpp"
#if __has_include("imc_describe_table.hpp")
// IMC_TESTEE_MESSAGE_TYPES(X): every message type of the generated library,
// written by conformance/backends/cpp.py from the generated headers.
#include "imc_describe_table.hpp"
#endif

namespace {

namespace json = imc::json;

std::string error_reply(imc::Error e) {
  std::string out = "{\"ok\":false,\"error\":";
  json::write_string(out, imc::error_name(e.code));
  out += ",\"detail\":";
  json::write_string(out, e.detail);
  out += '}';
  return out;
}

std::string info() {
  std::string out = "{\"ok\":true,\"backend\":\"cpp\",\"spec_md5\":";
  json::write_string(out, imc::spec::md5);
  out += ",\"messages\":" + std::to_string(imc::spec::message_count) + '}';
  return out;
}

/// A message per id, decoded into again by every decode of that id.
std::unordered_map<std::uint16_t, std::unique_ptr<imc::Message>> reused;

std::string decode(const json::Value& request) {
  const json::Value* hex = request.find("hex");
  const json::Value* strict = request.find("strict");
  std::vector<std::uint8_t> bytes;
  if (hex == nullptr || !hex->is_string() || !json::read_hex(hex->text(), bytes)) {
    return error_reply({imc::Errc::bad_value, "hex: not a string of hex digits"});
  }
  imc::DecodeOptions options;
  if (strict != nullptr) {
    if (!strict->is_bool()) return error_reply({imc::Errc::bad_value, "strict: not a boolean"});
    options.strict = strict->boolean();
  }
  auto message = imc::decode(bytes, options);
  if (!message) return error_reply(message.error());
  // The same packet decoded into a message kept from the last decode of this
  // id (other lengths, list sizes and nulls), whose storage is reused, must
  // come out equal: that path is not the new message's.
  std::unique_ptr<imc::Message>& kept = reused[(*message)->message_id()];
  if (!kept) kept = imc::make_message((*message)->message_id());
  if (imc::Error e = imc::decode(bytes, *kept, options); e || !(*kept == **message)) {
    return error_reply({imc::Errc::bad_value, "testee: decoding into a reused message differs"});
  }
  std::string text;
  json::write_message(text, **message);
  // the message as an object, then the same text as a string: the runner
  // compares the text byte for byte with every other backend's
  std::string out = "{\"ok\":true,\"message\":" + text + ",\"json\":";
  json::write_string(out, text);
  out += '}';
  return out;
}

#ifdef IMC_TESTEE_MESSAGE_TYPES
/// One entry of the describe reply, from the type's own constants.
template <class T>
void describe_one(std::string& out) {
  if (out.back() != '[') out += ',';
  out += "{\"id\":" + std::to_string(T::ID) + ",\"abbrev\":";
  json::write_string(out, T::ABBREV);
  out += ",\"fixed_size\":" + (T::IS_FIXED ? std::to_string(T::MIN_SIZE) : std::string("null"));
  out += ",\"min_size\":" + std::to_string(T::MIN_SIZE) + ",\"flags\":[";
  for (std::size_t i = 0; i < T::FLAGS.size(); ++i) {
    if (i > 0) out += ',';
    json::write_string(out, T::FLAGS[i]);
  }
  out += "],\"deprecated\":";
  out += T::DEPRECATED ? "true" : "false";
  out += ",\"fingerprint\":";
  std::string_view print;
  for (const auto& e : imc::spec::wire_fingerprints) {
    if (e.id == T::ID) print = e.fingerprint;
  }
  json::write_string(out, print);
  out += '}';
}
#endif

std::string describe() {
#ifdef IMC_TESTEE_MESSAGE_TYPES
  std::string out = "{\"ok\":true,\"messages\":[";
#define IMC_TESTEE_DESCRIBE(T) describe_one<imc::T>(out);
  IMC_TESTEE_MESSAGE_TYPES(IMC_TESTEE_DESCRIBE)
#undef IMC_TESTEE_DESCRIBE
  out += "]}";
  return out;
#else
  return error_reply({imc::Errc::bad_value, "describe: built without imc_describe_table.hpp"});
#endif
}

std::string encode(const json::Value& request) {
  for (const json::Value::Member& m : request.members()) {
    if (m.key != "op" && m.key != "message" && m.key != "byte_order") {
      return error_reply({imc::Errc::bad_value, "unknown key in an encode request"});
    }
  }
  imc::ByteOrder order = imc::ByteOrder::little;
  if (const json::Value* bo = request.find("byte_order")) {
    if (bo->is_string() && bo->text() == "big") {
      order = imc::ByteOrder::big;
    } else if (!bo->is_string() || bo->text() != "little") {
      return error_reply({imc::Errc::bad_value, "byte_order: not \"little\" or \"big\""});
    }
  }
  const json::Value* m = request.find("message");
  if (m == nullptr) return error_reply({imc::Errc::bad_value, "no message"});
  auto message = json::from_value(*m);
  if (!message) return error_reply(message.error());
  auto bytes = imc::encode(**message, order);
  if (!bytes) return error_reply(bytes.error());
  std::string out = "{\"ok\":true,\"hex\":\"";
  json::write_hex(out, bytes->data(), bytes->size());
  out += "\"}";
  return out;
}

/// The events of imc::framing::Framer for the stream hex, fed chunk bytes at a
/// time (all at once without chunk).
std::string frame(const json::Value& request) {
  const json::Value* hex = request.find("hex");
  std::vector<std::uint8_t> bytes;
  if (hex == nullptr || !hex->is_string() || !json::read_hex(hex->text(), bytes)) {
    return error_reply({imc::Errc::bad_value, "hex: not a string of hex digits"});
  }
  std::size_t chunk = bytes.empty() ? 1 : bytes.size();
  if (const json::Value* c = request.find("chunk")) {
    const std::string& digits = c->text();
    const bool integer =
        c->is_number() && !digits.empty() && digits.size() <= 15 && digits[0] != '0' &&
        std::all_of(digits.begin(), digits.end(), [](char d) { return d >= '0' && d <= '9'; });
    if (!integer) return error_reply({imc::Errc::bad_value, "chunk: not an integer > 0"});
    chunk = static_cast<std::size_t>(std::stoull(digits));
  }
  imc::framing::Framer framer;
  std::vector<imc::framing::Event> events;
  for (std::size_t at = 0; at < bytes.size(); at += chunk) {
    framer.feed(bytes.data() + at, std::min(chunk, bytes.size() - at), events);
  }
  framer.finish(events);
  std::string out = "{\"ok\":true,\"events\":[";
  for (std::size_t k = 0; k < events.size(); ++k) {
    const imc::framing::Event& e = events[k];
    if (k > 0) out += ',';
    out += "{\"offset\":" + std::to_string(e.offset) + ",\"length\":" + std::to_string(e.length);
    if (e.is_packet()) {
      out += ",\"kind\":\"packet\",\"hex\":\"";
      json::write_hex(out, e.data.data(), e.data.size());
      out += "\"}";
    } else {
      out += ",\"kind\":\"skipped\",\"reason\":";
      json::write_string(out, imc::framing::skip_reason_name(e.reason));
      out += '}';
    }
  }
  out += "]}";
  return out;
}

std::string reply(const std::string& line) {
  auto request = json::parse(line);
  if (!request) return error_reply({imc::Errc::bad_value, "not a JSON request"});
  const json::Value* op = request->find("op");
  if (!request->is_object() || op == nullptr || !op->is_string()) {
    return error_reply({imc::Errc::bad_value, "no op"});
  }
  if (op->text() == "info") return info();
  if (op->text() == "describe") return describe();
  if (op->text() == "decode") return decode(*request);
  if (op->text() == "encode") return encode(*request);
  if (op->text() == "frame") return frame(*request);
  return error_reply({imc::Errc::bad_value, "unknown op"});
}

}  // namespace

int main() {
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::string out;
    try {
      out = reply(line);
    } catch (const std::exception&) {
      out = error_reply({imc::Errc::bad_value, "request too large"});
    }
    std::cout << out << '\n' << std::flush;
  }
  return 0;
}
