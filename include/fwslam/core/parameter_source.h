#pragma once
// A source of named settings values (the config module's SettingsReader over
// a YAML file), seen through the few calls a component needs to parse its own
// keys without depending on the module that reads files: a camera model in
// geometry reads its lens keys through it (geometry/camera_factory.h).
//
// Reads record their problems in the source instead of throwing, so that the
// loader can report every bad key of a file in one error.

#include <set>
#include <string>

namespace fwslam {

class ParameterSource {
 public:
  virtual ~ParameterSource() = default;

  /// Names the source in messages (the settings file's path).
  virtual const std::string& Path() const = 0;
  virtual bool Has(const std::string& key) const = 0;
  /// Optional keys: leave *value untouched when the key is absent; record a
  /// problem (and leave *value untouched) on a wrong type or a value outside
  /// [min, max]. Return whether a valid value was read.
  virtual bool Read(const std::string& key, double* value, double min, double max) = 0;
  virtual bool Read(const std::string& key, int* value, int min, int max) = 0;
  virtual bool Read(const std::string& key, bool* value) = 0;
  /// When `allowed` is non-empty the value must be one of them.
  virtual bool Read(const std::string& key, std::string* value, const std::set<std::string>& allowed) = 0;
  /// Marks a key as read without reading it.
  virtual void Ignore(const std::string& key) = 0;
  /// Records a problem of `key` (phrased to follow "key '<key>': ").
  virtual void AddError(const std::string& key, const std::string& problem) = 0;
};

}  // namespace fwslam
