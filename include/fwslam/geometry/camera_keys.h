#pragma once
// The lens keys of one camera in a settings file, as a camera model reads them
// (geometry/camera_factory.h): ORB-SLAM3's old style (Camera.fx, Camera.k1, ...)
// or its File.version "1.0" style (Camera1.fx, Camera1.k1, ...). The keys
// come from a ParameterSource (the config module's SettingsReader), which
// collects every problem for one error naming the file.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fwslam/core/parameter_source.h"

namespace fwslam {

class CameraModel;
struct PinholeIntrinsics;

class CameraKeys {
 public:
  /// `source` must outlive this object.
  CameraKeys(ParameterSource& source, bool version_1_0)
      : source_(source), prefix_(version_1_0 ? "Camera1." : "Camera.") {}

  ParameterSource& Source() { return source_; }
  /// "Camera1." or "Camera.".
  const std::string& Prefix() const { return prefix_; }
  bool Has(const std::string& name) const { return source_.Has(prefix_ + name); }

  /// A required lens number (prefix + name) in [min, max].
  bool ReadRequired(const std::string& name, double* value, double min, double max);
  /// An optional lens number; absent leaves *value.
  bool ReadOptional(const std::string& name, double* value);
  /// Coefficients given all together or not at all (a partial set is an
  /// editing mistake, not a lens without distortion); absent ones stay.
  void ReadGroup(const std::vector<std::string>& names, const std::vector<double*>& values);

 private:
  /// A key spelled the other key style's way (Camera.fx in a File.version
  /// "1.0" file, Camera1.fx in an old one) is the commonest mistake when
  /// editing ORB-SLAM3 files, and would otherwise go unread. Reports it on the
  /// expected key; returns whether it did.
  bool ReportWrongKeyStyle(const std::string& name, bool required);

  ParameterSource& source_;
  std::string prefix_;
};

/// Makes a model once the loader knows its pinhole part and image size (the
/// working size, after any resize; the lens keys stay as read).
using CameraBuilder =
    std::function<std::unique_ptr<CameraModel>(const PinholeIntrinsics& intrinsics, int width, int height)>;

/// A camera model's settings entry: reads the model's own keys (its
/// distortion; fx, fy, cx, cy and the image size are common and read by the
/// loader) and returns its builder. Problems go to keys.Source().
using CameraParser = std::function<CameraBuilder(CameraKeys& keys)>;

}  // namespace fwslam
