// The Camera.* / Camera1.* section of a settings file (see config/settings.h
// and config/reference.yaml for every key): the keys every model shares here,
// the model's own keys by the model (geometry/camera_factory.h).

#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fwslam/config/settings.h"
#include "fwslam/geometry/camera_factory.h"

namespace fwslam {
namespace {

// Bounds that only reject nonsense; real cameras are far inside them.
constexpr int kMaxImageSidePx = 100000;
constexpr double kMinFocalPx = 1.0;
constexpr double kMaxFocalPx = 1e6;
constexpr double kMinFps = 0.1;
constexpr double kMaxFps = 10000.0;
constexpr double kMinImageScale = 0.01;
constexpr double kMaxImageScale = 4.0;
constexpr double kDefaultFps = 30.0;

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// The principal point must lie on the image (before any resize).
void CheckPrincipalPoint(SettingsReader& reader, const std::string& key, double value, int size) {
  if (value < 0 || value > size) {
    reader.AddError(key, "value " + Number(value) + " must lie on the image, in [0, " +
                             std::to_string(size) + "]");
  }
}

// Working size from Camera.newWidth/newHeight (either may be given alone, the
// other side keeps its size, as in ORB-SLAM3) or Camera.imageScale.
void ReadResize(SettingsReader& reader, Settings* settings) {
  int new_width = settings->input_width;
  int new_height = settings->input_height;
  const bool has_new_width = reader.Read("Camera.newWidth", &new_width, 1, kMaxImageSidePx);
  const bool has_new_height = reader.Read("Camera.newHeight", &new_height, 1, kMaxImageSidePx);
  double scale = 1.0;
  if (reader.Read("Camera.imageScale", &scale, kMinImageScale, kMaxImageScale)) {
    if (has_new_width || has_new_height || reader.Has("Camera.newWidth") ||
        reader.Has("Camera.newHeight")) {
      reader.AddError("Camera.imageScale", "cannot be combined with Camera.newWidth/newHeight");
      return;
    }
    new_width = static_cast<int>(std::lround(settings->input_width * scale));
    new_height = static_cast<int>(std::lround(settings->input_height * scale));
    if (new_width < 1 || new_height < 1) {
      reader.AddError("Camera.imageScale", "value " + Number(scale) + " makes the image empty");
      return;
    }
  }
  settings->width = new_width;
  settings->height = new_height;
}

// Intrinsics of the resized image. With pixel centres at integer coordinates
// (core/types.h) and cv::resize's centre-aligned sampling, a pixel u maps to
// (u + 0.5) s - 0.5; ORB-SLAM3 scales cx by s alone, 0.5 (1 - s) px apart.
PinholeIntrinsics ScaleIntrinsics(const PinholeIntrinsics& k, double sx, double sy) {
  return {k.fx * sx, k.fy * sy, (k.cx + 0.5) * sx - 0.5, (k.cy + 0.5) * sy - 0.5};
}

}  // namespace

void ReadCameraSettings(SettingsReader& reader, Settings* settings, const CameraFactory& cameras) {
  const size_t errors_before = reader.Errors().size();
  std::string version;
  settings->version_1_0 = reader.Read("File.version", &version, std::set<std::string>{"1.0"});
  CameraKeys lens(reader, settings->version_1_0);

  std::string type = "PinHole";  // ORB-SLAM2 files have no Camera.type.
  if (settings->version_1_0) {
    reader.ReadRequired("Camera.type", &type, cameras.Types());
  } else {
    reader.Read("Camera.type", &type, cameras.Types());
  }

  PinholeIntrinsics intrinsics;
  lens.ReadRequired("fx", &intrinsics.fx, kMinFocalPx, kMaxFocalPx);
  lens.ReadRequired("fy", &intrinsics.fy, kMinFocalPx, kMaxFocalPx);
  lens.ReadRequired("cx", &intrinsics.cx, -kMaxFocalPx, kMaxFocalPx);
  lens.ReadRequired("cy", &intrinsics.cy, -kMaxFocalPx, kMaxFocalPx);
  // The model reads its own keys (a rejected type keeps the default's).
  const CameraBuilder build = cameras.Knows(type) ? cameras.Parse(type, lens) : CameraBuilder();

  const bool has_width =
      reader.ReadRequired("Camera.width", &settings->input_width, 1, kMaxImageSidePx);
  const bool has_height =
      reader.ReadRequired("Camera.height", &settings->input_height, 1, kMaxImageSidePx);
  if (has_width && lens.Has("cx")) {
    CheckPrincipalPoint(reader, lens.Prefix() + "cx", intrinsics.cx, settings->input_width);
  }
  if (has_height && lens.Has("cy")) {
    CheckPrincipalPoint(reader, lens.Prefix() + "cy", intrinsics.cy, settings->input_height);
  }
  if (has_width && has_height) ReadResize(reader, settings);

  if (!reader.Has("Camera.fps")) {
    settings->fps = kDefaultFps;
    settings->warnings.push_back(reader.Path() + ": key 'Camera.fps' is missing, assuming " +
                                 Number(kDefaultFps) + " fps");
  } else {
    reader.Read("Camera.fps", &settings->fps, kMinFps, kMaxFps);
  }
  reader.Read("Camera.RGB", &settings->rgb);

  if (reader.Errors().size() != errors_before || !build) return;  // No camera from a broken section.
  const double sx = static_cast<double>(settings->width) / settings->input_width;
  const double sy = static_cast<double>(settings->height) / settings->input_height;
  settings->camera = build(ScaleIntrinsics(intrinsics, sx, sy), settings->width, settings->height);
}

}  // namespace fwslam
