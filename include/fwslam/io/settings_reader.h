#pragma once
// Reads a settings file (OpenCV FileStorage YAML, ORB-SLAM3's flat dotted key
// style such as "Camera.fx") once, collecting every problem: a missing
// required key, a value of the wrong type or out of range. ThrowIfErrors()
// then reports them all in one Error naming the file and each key. Keys never
// read are listed by UnknownKeys() so callers can warn about typos.
//
// Only the io module reads YAML; algorithms receive typed config structs.

#include <limits>
#include <set>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace fwslam {

class SettingsReader {
 public:
  /// Opens and parses the file; throws Error naming it if missing or not YAML.
  explicit SettingsReader(const std::string& path);

  const std::string& Path() const { return path_; }
  bool Has(const std::string& key) const;

  /// Optional keys: leave *value untouched when the key is absent; record an
  /// error (and leave *value untouched) on a wrong type or out-of-range value.
  /// Return whether a valid value was read.
  bool Read(const std::string& key, double* value,
            double min = -std::numeric_limits<double>::infinity(),
            double max = std::numeric_limits<double>::infinity());
  bool Read(const std::string& key, int* value, int min = std::numeric_limits<int>::min(),
            int max = std::numeric_limits<int>::max());
  /// Accepts 0/1, true/false (any case).
  bool Read(const std::string& key, bool* value);
  /// When `allowed` is non-empty the value must be one of them.
  bool Read(const std::string& key, std::string* value, const std::set<std::string>& allowed = {});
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
  void Ignore(const std::string& key) { consumed_.insert(key); }
  /// Marks every key starting with `prefix` as known.
  void IgnorePrefix(const std::string& prefix);

  void AddError(const std::string& key, const std::string& problem);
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
