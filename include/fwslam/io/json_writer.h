#pragma once
// A small streaming JSON writer for the machine-readable outputs (mono_fw's
// stats.json). Writes RFC 8259 JSON: strings escaped, non-finite numbers as
// null (JSON has no NaN or infinity), doubles as the shortest text that reads
// back to the same value. Nesting errors (a value where a key is due, an
// unbalanced End) are programming errors and throw Error.

#include <ostream>
#include <string>
#include <vector>

namespace fwslam {

class JsonWriter {
 public:
  /// `indent` spaces per nesting level; 0 writes one line.
  explicit JsonWriter(std::ostream& out, int indent = 2);

  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  /// The key of the next value; only inside an object.
  JsonWriter& Key(const std::string& key);

  JsonWriter& Value(double value);
  JsonWriter& Value(int value) { return Signed(value); }
  JsonWriter& Value(long value) { return Signed(value); }
  JsonWriter& Value(long long value) { return Signed(value); }
  JsonWriter& Value(unsigned value) { return Unsigned(value); }
  JsonWriter& Value(unsigned long value) { return Unsigned(value); }
  JsonWriter& Value(unsigned long long value) { return Unsigned(value); }
  JsonWriter& Value(bool value);
  JsonWriter& Value(const std::string& value);
  JsonWriter& Value(const char* value) { return Value(std::string(value)); }
  JsonWriter& Null();

  /// Key(key).Value(value).
  template <typename T>
  JsonWriter& Field(const std::string& key, const T& value) {
    return Key(key).Value(value);
  }

  /// Whether every object and array opened has been closed.
  bool Complete() const { return stack_.empty() && wrote_root_; }

  /// `text` as a JSON string literal, quotes included.
  static std::string Quote(const std::string& text);

 private:
  JsonWriter& Signed(long long value);
  JsonWriter& Unsigned(unsigned long long value);
  /// Separator, newline and indentation before a value or key.
  void Prefix(bool is_key);
  void Open(char bracket, bool is_object);
  void Close(bool is_object);
  void NewLine();

  struct Level {
    bool is_object = false;
    bool empty = true;
    bool key_pending = false;  ///< A key was written; its value comes next.
  };
  std::ostream& out_;
  const int indent_;
  std::vector<Level> stack_;
  bool wrote_root_ = false;
};

}  // namespace fwslam
