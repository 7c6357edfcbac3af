#pragma once
// Reads one settings section into its Options struct: the SettingsReader
// checks presence and type of each key, the struct's Problems() the ranges
// and cross-key rules (the one place they are written), judged once all keys
// of the section are read, so that the order of the keys in the file does not
// matter. A problem of a key the file set is reported on it with its value
// ("key 'K': value V must be ...") where that key's read fell among the
// reader's errors (the file's key order, as the type errors), and the field
// gets its previous value back; a problem of a key the file did not set (a
// cross-key rule broken by another key) follows the section's errors. Every
// problem lands in the SettingsReader, which throws them all together.

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "fwslam/config/settings_reader.h"
#include "fwslam/core/option_problems.h"

namespace fwslam {

/// A settings value as messages and logs show it.
inline std::string OptionText(double value) { return OptionNumber(value); }
inline std::string OptionText(float value) { return OptionNumber(value); }
inline std::string OptionText(int value) { return std::to_string(value); }
inline std::string OptionText(size_t value) { return std::to_string(value); }
inline std::string OptionText(bool value) { return value ? "1" : "0"; }
inline std::string OptionText(const std::string& value) { return "\"" + value + "\""; }

template <typename Options>
class SectionReader {
 public:
  /// `options` must outlive this object; its Problems() judges the values.
  SectionReader(SettingsReader& reader, Options* options) : reader_(reader), options_(options) {}

  /// `field` must be a member of *options.
  template <typename T>
  SectionReader& Read(const std::string& key, T* field) {
    const T previous = *field;
    const size_t errors_before = reader_.Errors().size();
    if (reader_.Read(key, field)) {
      read_.push_back({key, errors_before, OptionText(*field), [field, previous] { *field = previous; }});
    } else if (reader_.Errors().size() != errors_before) {
      type_errors_.insert(key);
    }
    return *this;
  }

  /// Judges the section (call once, after every Read).
  void Finish() {
    const OptionProblems problems = options_->Problems();
    std::set<std::string> reported = type_errors_;  // One error per key.
    size_t inserted = 0;
    for (const KeyRead& read : read_) {
      for (const OptionProblem& p : problems) {
        if (p.key != read.key) continue;
        if (reported.insert(read.key).second) {
          reader_.InsertError(read.errors_before + inserted, read.key, "value " + read.value + " " + p.problem);
          ++inserted;
          read.restore();
        }
        break;
      }
    }
    for (const OptionProblem& p : problems) {
      if (reported.insert(p.key).second) reader_.AddError(p.key, p.problem);
    }
  }

 private:
  struct KeyRead {
    std::string key;
    size_t errors_before;          ///< Reader errors when the key was read: where its error goes.
    std::string value;             ///< As read, for the message.
    std::function<void()> restore; ///< Puts the field's previous value back.
  };

  SettingsReader& reader_;
  Options* options_;
  std::vector<KeyRead> read_;         ///< In read order.
  std::set<std::string> type_errors_; ///< Keys the reader rejected (absent or wrong type).
};

}  // namespace fwslam
