#pragma once
// Reads a settings file (OpenCV FileStorage YAML, ORB-SLAM3's flat dotted key
// style such as "Camera.fx") once, collecting every problem: a missing
// required key, a value of the wrong type or out of range. ThrowIfErrors()
// then reports them all in one Error naming the file and each key. Keys never
// read are listed by UnknownKeys() so callers can warn about typos.
//
// Only the config module reads YAML; algorithms receive typed config structs.
// It is the ParameterSource through which camera models parse their own keys
// (geometry/camera_factory.h). Value ranges belong to each Options struct's
// Problems() (config/section_reader.h applies them); the bounded Read
// overloads serve keys that have no Options struct (Camera.*).

#include <limits>
#include <set>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/parameter_source.h"

namespace fwslam {

class SettingsReader final : public ParameterSource {
 public:
  /// Opens and parses the file; throws Error naming it if missing or not YAML.
  explicit SettingsReader(const std::string& path);

  const std::string& Path() const override { return path_; }
  bool Has(const std::string& key) const override;

  /// Optional keys: leave *value untouched when the key is absent; record an
  /// error (and leave *value untouched) on a wrong type or out-of-range value.
  /// Return whether a valid value was read.
  bool Read(const std::string& key, double* value, double min, double max) override;
  bool Read(const std::string& key, double* value) {
    return Read(key, value, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  }
  bool Read(const std::string& key, int* value, int min, int max) override;
  bool Read(const std::string& key, int* value) {
    return Read(key, value, std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  }
  /// A non-negative integer (counts and sizes).
  bool Read(const std::string& key, size_t* value);
  /// A number stored as float (the value is rounded to float).
  bool Read(const std::string& key, float* value);
  /// Accepts 0/1, true/false (any case).
  bool Read(const std::string& key, bool* value) override;
  /// When `allowed` is non-empty the value must be one of them.
  bool Read(const std::string& key, std::string* value, const std::set<std::string>& allowed) override;
  bool Read(const std::string& key, std::string* value) { return Read(key, value, {}); }
  /// A list of numbers (YAML sequence) or an OpenCV matrix node.
  bool Read(const std::string& key, std::vector<double>* values);

  /// As Read, but a missing key is an error too.
  template <typename T, typename... Bounds>
  bool ReadRequired(const std::string& key, T* value, Bounds&&... bounds) {
    if (!Has(key)) {
      AddError(key, "required key is missing");
      return false;
    }
    return Read(key, value, std::forward<Bounds>(bounds)...);
  }

  /// Marks a key as known without reading it (keys of other tools, viewers).
  void Ignore(const std::string& key) override { consumed_.insert(key); }
  /// Marks every key starting with `prefix` as known.
  void IgnorePrefix(const std::string& prefix);

  void AddError(const std::string& key, const std::string& problem) override;
  /// As AddError, as the index-th error (keeps the errors in the file's key order).
  void InsertError(size_t index, const std::string& key, const std::string& problem);
  bool HasErrors() const { return !errors_.empty(); }
  const std::vector<std::string>& Errors() const { return errors_; }
  /// Throws Error("<file>: key 'A': ...; key 'B': ...") if anything was wrong.
  void ThrowIfErrors() const;
  /// Top-level keys present in the file that nothing read or ignored.
  std::vector<std::string> UnknownKeys() const;

 private:
  cv::FileNode Node(const std::string& key);

  std::string path_;
  cv::FileStorage storage_;
  std::set<std::string> consumed_;
  std::vector<std::string> errors_;
};

}  // namespace fwslam
