#include "fwslam/io/json_writer.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "fwslam/core/error.h"

namespace fwslam {
JsonWriter::JsonWriter(std::ostream& out, int indent) : out_(out), indent_(indent) {
  if (indent < 0) throw Error("JsonWriter: indent must be >= 0");
}

std::string JsonWriter::Quote(const std::string& text) {
  std::string quoted = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    switch (c) {
      case '"': quoted += "\\\""; break;
      case '\\': quoted += "\\\\"; break;
      case '\n': quoted += "\\n"; break;
      case '\r': quoted += "\\r"; break;
      case '\t': quoted += "\\t"; break;
      case '\b': quoted += "\\b"; break;
      case '\f': quoted += "\\f"; break;
      default:
        if (byte < 0x20) {
          char escape[8];
          std::snprintf(escape, sizeof(escape), "\\u%04x", byte);
          quoted += escape;
        } else {
          quoted += c;  // UTF-8 passes through unchanged.
        }
    }
  }
  return quoted + "\"";
}

void JsonWriter::NewLine() {
  if (indent_ == 0) return;
  out_ << '\n' << std::string(static_cast<size_t>(indent_) * stack_.size(), ' ');
}

void JsonWriter::Prefix(bool is_key) {
  if (stack_.empty()) {
    if (wrote_root_) throw Error("JsonWriter: a second top-level value");
    if (is_key) throw Error("JsonWriter: a key outside an object");
    wrote_root_ = true;
    return;
  }
  Level& level = stack_.back();
  if (level.is_object) {
    if (is_key == level.key_pending) {
      throw Error(is_key ? "JsonWriter: two keys in a row" : "JsonWriter: a value without a key in an object");
    }
    if (!is_key) {
      level.key_pending = false;
      return;  // The value follows its key on the same line.
    }
    level.key_pending = true;
  } else if (is_key) {
    throw Error("JsonWriter: a key inside an array");
  }
  if (!level.empty) out_ << ',';
  level.empty = false;
  NewLine();
}

void JsonWriter::Open(char bracket, bool is_object) {
  Prefix(false);
  out_ << bracket;
  stack_.push_back({is_object, true, false});
}

void JsonWriter::Close(bool is_object) {
  if (stack_.empty() || stack_.back().is_object != is_object) {
    throw Error(is_object ? "JsonWriter: EndObject without an open object"
                          : "JsonWriter: EndArray without an open array");
  }
  if (stack_.back().key_pending) throw Error("JsonWriter: a key without a value");
  const bool empty = stack_.back().empty;
  stack_.pop_back();
  if (!empty) NewLine();
  out_ << (is_object ? '}' : ']');
  if (stack_.empty() && indent_ > 0) out_ << '\n';
}

JsonWriter& JsonWriter::BeginObject() {
  Open('{', true);
  return *this;
}

JsonWriter& JsonWriter::EndObject() {
  Close(true);
  return *this;
}

JsonWriter& JsonWriter::BeginArray() {
  Open('[', false);
  return *this;
}

JsonWriter& JsonWriter::EndArray() {
  Close(false);
  return *this;
}

JsonWriter& JsonWriter::Key(const std::string& key) {
  Prefix(true);
  out_ << Quote(key) << (indent_ > 0 ? ": " : ":");
  return *this;
}

JsonWriter& JsonWriter::Value(double value) {
  if (!std::isfinite(value)) return Null();
  Prefix(false);
  // The shortest text that reads back to the same double (C++17 to_chars).
  char text[32];
  const std::to_chars_result end = std::to_chars(text, text + sizeof(text), value);
  out_.write(text, end.ptr - text);
  return *this;
}

JsonWriter& JsonWriter::Signed(long long value) {
  Prefix(false);
  out_ << value;
  return *this;
}

JsonWriter& JsonWriter::Unsigned(unsigned long long value) {
  Prefix(false);
  out_ << value;
  return *this;
}

JsonWriter& JsonWriter::Value(bool value) {
  Prefix(false);
  out_ << (value ? "true" : "false");
  return *this;
}

JsonWriter& JsonWriter::Value(const std::string& value) {
  Prefix(false);
  out_ << Quote(value);
  return *this;
}

JsonWriter& JsonWriter::Null() {
  Prefix(false);
  out_ << "null";
  return *this;
}

}  // namespace fwslam
