// The Camera.* / Camera1.* section of a settings file (see io/settings.h and
// config/reference.yaml for every key).

#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fwslam/geometry/kannala_brandt_camera.h"
#include "fwslam/io/settings.h"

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

const std::set<std::string> kCameraTypes = {"PinHole", "KannalaBrandt8"};

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// A lens key spelled in the other key style's way (Camera.fx in a
// File.version "1.0" file, Camera1.fx in an old one) is the commonest mistake
// when editing ORB-SLAM3 files, and would otherwise leave the key unread.
// Reports it as an error on the expected key; returns whether it did.
bool ReportWrongKeyStyle(SettingsReader& reader, const std::string& prefix, const std::string& name,
                         bool required) {
  const std::string key = prefix + name;
  const std::string other = (prefix == "Camera1." ? "Camera." : "Camera1.") + name;
  if (reader.Has(key) || !reader.Has(other)) return false;
  reader.Ignore(other);
  const std::string missing = required ? "required key is missing" : "missing";
  reader.AddError(key, prefix == "Camera1."
                           ? missing + " (the file has '" + other +
                                 "', but File.version \"1.0\" files use Camera1.*)"
                           : missing + " (the file has '" + other +
                                 "', which needs File.version: \"1.0\")");
  return true;
}

void ReadLensKey(SettingsReader& reader, const std::string& prefix, const std::string& name,
                 double* value, double min, double max) {
  if (!ReportWrongKeyStyle(reader, prefix, name, true)) {
    reader.ReadRequired(prefix + name, value, min, max);
  }
}

// Distortion coefficients that are given all together or not at all (a
// partial set is an editing mistake, not a lens without distortion). Values
// of absent keys stay 0.
void ReadCoefficientGroup(SettingsReader& reader, const std::string& prefix,
                          const std::vector<std::string>& names, const std::vector<double*>& values) {
  bool wrong_style = false;
  for (const auto& name : names) {
    wrong_style = ReportWrongKeyStyle(reader, prefix, name, false) || wrong_style;
  }
  if (wrong_style) return;
  std::string present;
  for (const auto& name : names) {
    if (reader.Has(prefix + name)) present += (present.empty() ? "" : ", ") + prefix + name;
  }
  if (present.empty()) return;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string key = prefix + names[i];
    if (!reader.Has(key)) {
      reader.AddError(key, "missing while other distortion coefficients are given (" + present + ")");
    } else {
      reader.Read(key, values[i]);
    }
  }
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

void ReadCameraSettings(SettingsReader& reader, Settings* settings) {
  const size_t errors_before = reader.Errors().size();
  std::string version;
  settings->version_1_0 = reader.Read("File.version", &version, std::set<std::string>{"1.0"});
  const std::string lens = settings->version_1_0 ? "Camera1." : "Camera.";

  std::string type = "PinHole";  // ORB-SLAM2 files have no Camera.type.
  if (settings->version_1_0) {
    reader.ReadRequired("Camera.type", &type, kCameraTypes);
  } else {
    reader.Read("Camera.type", &type, kCameraTypes);
  }

  PinholeIntrinsics intrinsics;
  ReadLensKey(reader, lens, "fx", &intrinsics.fx, kMinFocalPx, kMaxFocalPx);
  ReadLensKey(reader, lens, "fy", &intrinsics.fy, kMinFocalPx, kMaxFocalPx);
  ReadLensKey(reader, lens, "cx", &intrinsics.cx, -kMaxFocalPx, kMaxFocalPx);
  ReadLensKey(reader, lens, "cy", &intrinsics.cy, -kMaxFocalPx, kMaxFocalPx);

  PinholeRadTanCamera::Distortion radtan;
  KannalaBrandt8Camera::Distortion fisheye;
  if (type == "KannalaBrandt8") {
    ReadCoefficientGroup(reader, lens, {"k1", "k2", "k3", "k4"},
                         {&fisheye.k1, &fisheye.k2, &fisheye.k3, &fisheye.k4});
  } else {
    ReadCoefficientGroup(reader, lens, {"k1", "k2", "p1", "p2"},
                         {&radtan.k1, &radtan.k2, &radtan.p1, &radtan.p2});
    if (!ReportWrongKeyStyle(reader, lens, "k3", false)) reader.Read(lens + "k3", &radtan.k3);
  }

  const bool has_width =
      reader.ReadRequired("Camera.width", &settings->input_width, 1, kMaxImageSidePx);
  const bool has_height =
      reader.ReadRequired("Camera.height", &settings->input_height, 1, kMaxImageSidePx);
  if (has_width && reader.Has(lens + "cx")) {
    CheckPrincipalPoint(reader, lens + "cx", intrinsics.cx, settings->input_width);
  }
  if (has_height && reader.Has(lens + "cy")) {
    CheckPrincipalPoint(reader, lens + "cy", intrinsics.cy, settings->input_height);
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

  if (reader.Errors().size() != errors_before) return;  // No camera from a broken section.
  const double sx = static_cast<double>(settings->width) / settings->input_width;
  const double sy = static_cast<double>(settings->height) / settings->input_height;
  const PinholeIntrinsics working = ScaleIntrinsics(intrinsics, sx, sy);
  if (type == "KannalaBrandt8") {
    settings->camera =
        std::make_shared<KannalaBrandt8Camera>(working, fisheye, settings->width, settings->height);
  } else {
    settings->camera =
        std::make_shared<PinholeRadTanCamera>(working, radtan, settings->width, settings->height);
  }
}

}  // namespace fwslam
