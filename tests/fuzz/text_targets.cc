// The text formats' targets: settings YAML, times.txt / rgb.txt, the GPS CSV,
// the ENU track and the TUM trajectory. Each parses as the product does and
// checks what the parser promises of its value.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz_targets.h"
#include "fwslam/config/settings.h"
#include "fwslam/config/system_settings.h"
#include "fwslam/io/gps_csv.h"
#include "fwslam/io/image_sequence.h"
#include "fwslam/io/trajectory_io.h"

namespace fwslam::fuzz {
namespace {

namespace fs = std::filesystem;

bool Printable(const std::string& text) {
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) return false;
  }
  return true;
}

/// "" when every line is printable and names a file (starts with "<something>: ").
std::string CheckLines(const std::vector<std::string>& lines, const std::string& what) {
  for (const std::string& line : lines) {
    if (!Printable(line) || line.find(": ") == std::string::npos) return what + " is not one printable line: '" + line + "'";
  }
  return "";
}

/// Empty image files 000000.png ... in folder/images (the sequence reader lists, never decodes, at Open).
void MakeImages(const fs::path& folder) {
  const fs::path images = folder / "images";
  if (fs::is_directory(images)) return;
  fs::create_directories(images);
  for (int i = 0; i < kSequenceImages; ++i) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    std::ofstream touch(images / name);
  }
}

/// The promises of ImageSequence::Open: frames, finite strictly increasing timestamps, one-line warnings.
std::string CheckSequence(const ImageSequence& sequence, size_t max_frames) {
  if (sequence.size() == 0 || sequence.size() > max_frames) {
    return "a sequence of " + std::to_string(sequence.size()) + " frames";
  }
  for (size_t i = 0; i < sequence.size(); ++i) {
    if (!std::isfinite(sequence.timestamp(i))) return "timestamp " + std::to_string(i) + " is not finite";
    if (i > 0 && !(sequence.timestamp(i) > sequence.timestamp(i - 1))) {
      return "timestamp " + std::to_string(i) + " is not after the previous one";
    }
  }
  return CheckLines(sequence.warnings(), "a warning");
}

}  // namespace

std::string ParseSettings(const std::string&, const std::string& file) {
  const Settings settings = LoadSettings(file);
  const SystemSettings system = ToSystemSettings(settings);
  system.Check();
  if (DescribeSettings(settings).empty()) return "no description";
  return CheckLines(settings.warnings, "a settings warning");
}

std::string ParseTimesTxt(const std::string&, const std::string& file) {
  const fs::path folder = fs::path(file).parent_path();
  MakeImages(folder);
  return CheckSequence(*ImageSequence::Open(folder.string(), 30.0), kSequenceImages);
}

std::string ParseRgbTxt(const std::string&, const std::string& file) {
  const fs::path folder = fs::path(file).parent_path();
  // Every line lists one frame: at most as many frames as the file has lines.
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const std::string bytes = text.str();
  const size_t lines = static_cast<size_t>(std::count(bytes.begin(), bytes.end(), '\n')) + 1;
  return CheckSequence(*ImageSequence::Open(folder.string(), 30.0), lines);
}

std::string ParseGpsCsv(const std::string&, const std::string& file) {
  const std::vector<GeodeticFix> fixes = ReadGpsCsv(file);
  if (fixes.empty()) return "no fixes";
  for (size_t i = 0; i < fixes.size(); ++i) {
    const GeodeticFix& fix = fixes[i];
    if (!std::isfinite(fix.t_s) || !std::isfinite(fix.altitude_m) || !(std::abs(fix.latitude_deg) <= 90) ||
        !(std::abs(fix.longitude_deg) <= 180)) {
      return "fix " + std::to_string(i) + " is not finite or out of range";
    }
    if (i > 0 && !(fix.t_s > fixes[i - 1].t_s)) return "fix " + std::to_string(i) + " is not after the previous one";
  }
  return "";
}

std::string ParseEnuTrack(const std::string&, const std::string& file) {
  const std::vector<EnuSample> samples = ReadEnuTrack(file);
  if (samples.empty()) return "no samples";
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i].t_s) || !samples[i].enu_m.allFinite()) {
      return "sample " + std::to_string(i) + " is not finite";
    }
    if (i > 0 && !(samples[i].t_s > samples[i - 1].t_s)) {
      return "sample " + std::to_string(i) + " is not after the previous one";
    }
  }
  return "";
}

std::string ParseTumTrajectory(const std::string&, const std::string& file) {
  const std::vector<StampedPose> poses = ReadTumTrajectory(file);
  for (size_t i = 0; i < poses.size(); ++i) {
    const SE3& T = poses[i].T_w_c;
    const Mat3 R = T.linear();
    if (!std::isfinite(poses[i].timestamp) || !T.translation().allFinite() || !R.allFinite() ||
        !(R.transpose() * R).isIdentity(1e-9) || !(std::abs(R.determinant() - 1.0) < 1e-9)) {
      return "pose " + std::to_string(i) + " is not a finite rigid transform";
    }
  }
  return "";
}

}  // namespace fwslam::fuzz
