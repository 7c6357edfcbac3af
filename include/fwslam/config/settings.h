#pragma once
// The settings of a run, parsed once from an ORB-SLAM3 monocular settings file
// into typed, validated structs (config/reference.yaml documents every key).
//
// Both ORB-SLAM3 key styles are read unchanged:
// - old style: Camera.fx/fy/cx/cy, Camera.k1/k2/p1/p2[/k3] (PinHole) or
//   Camera.k1..k4 (KannalaBrandt8), optional Camera.type (default PinHole, as
//   in ORB-SLAM2 files);
// - File.version: "1.0": Camera1.fx/fy/cx/cy, Camera1.k1.., required
//   Camera.type.
// Common to both: Camera.width/height, Camera.fps, Camera.RGB, ORBextractor.*,
// and a resize by Camera.newWidth/newHeight or Camera.imageScale. The camera
// models and their keys come from a CameraFactory (geometry/camera_factory.h).
// Our own sections: System.*, Tracking.*, LocalMapping.*, LoopClosing.*, MapMerging.*,
// ORBmatcher.* (config/slam_settings.h), Stabilizer.* and Enhancer.*
// (PreprocessorConfig, read by config/preprocess_settings.h).
//
// Every missing required key, wrong type or out-of-range value is collected
// and thrown as one Error naming the file and each key (ranges: each Options
// struct's Problems(), config/section_reader.h). Keys nobody reads are
// returned as warnings, except the ORB-SLAM3 keys FW-ORB-SLAM knowingly does
// not use (viewer, stereo, IMU, atlas files: see KnownUnusedKeys()).

#include <memory>
#include <string>
#include <vector>

#include "fwslam/config/settings_reader.h"
#include "fwslam/config/slam_settings.h"
#include "fwslam/features/orb_extractor_config.h"
#include "fwslam/geometry/camera_factory.h"
#include "fwslam/geometry/camera_model.h"
#include "fwslam/matching/orb_matcher.h"
#include "fwslam/preprocess/preprocessor.h"
#include "fwslam/slam/slam_options.h"
#include "fwslam/slam/system_config.h"

namespace fwslam {

struct Settings {
  std::string path;                 ///< The settings file read.
  bool version_1_0 = false;         ///< File.version "1.0" (Camera1.* keys) vs the old style.

  /// The lens model at the working resolution (width x height below): any
  /// Camera.newWidth/newHeight or Camera.imageScale resize already applied to
  /// its intrinsics. Immutable and shared, so Settings copies cheaply.
  std::shared_ptr<const CameraModel> camera;
  int input_width = 0;              ///< Camera.width: size of the images on disk, pixels.
  int input_height = 0;             ///< Camera.height.
  int width = 0;                    ///< Working width after resizing (= input_width if none).
  int height = 0;                   ///< Working height after resizing.
  double fps = 30;                  ///< Camera.fps, frames per second (default 30, warned).
  /// Camera.RGB: 1 if frames are in RGB order, 0 for BGR (OpenCV's order,
  /// which ImageSequence delivers). Default 0. ORB-SLAM3's example files say 1
  /// although imread gives BGR: only the grey conversion weights differ.
  bool rgb = false;

  ORBextractorConfig orb;           ///< ORBextractor.*
  SystemConfig system;              ///< System.*
  PreprocessorConfig preprocess;    ///< Stabilizer.*, Enhancer.*
  TrackingOptions tracking;         ///< Tracking.*
  LocalMappingOptions mapping;      ///< LocalMapping.* (thread_nice: see ToSystemSettings)
  LoopClosingOptions loop_closing;  ///< LoopClosing.* (derived fields: see ToSystemSettings)
  MapMergingOptions merging;        ///< MapMerging.*
  ORBmatcherOptions matcher;        ///< ORBmatcher.*

  /// Unknown keys and defaults worth knowing about, one line each, naming the file.
  std::vector<std::string> warnings;

  /// Throws Error naming the file and the first inconsistency (no camera,
  /// camera size other than width x height, non-positive sizes or fps, or a
  /// section's own Check()). LoadSettings calls it; hand-built Settings should.
  void Check() const;

  /// Whether images from the sequence must be resized to width x height.
  bool NeedsResize() const { return width != input_width || height != input_height; }
  /// Resizes a frame of input_width x input_height to the working size
  /// (INTER_AREA shrinking, INTER_LINEAR enlarging); returns it unchanged when
  /// no resize is configured. Throws Error naming the settings file if the
  /// frame has another size than Camera.width x Camera.height.
  cv::Mat ToWorkingSize(const cv::Mat& image) const;
};

/// Reads and validates a settings file; throws Error listing every problem.
/// Camera.type names one of `cameras`' models.
Settings LoadSettings(const std::string& path, const CameraFactory& cameras = CameraFactory::BuiltIn());

/// Multi-line human-readable effective values (to log at start-up).
std::string DescribeSettings(const Settings& settings);

// Section readers, usable alone (tests, tools). Each reads its keys from
// `reader`, records problems in it and leaves defaults where keys are absent.

/// Camera.* / Camera1.*: fills camera (a model of `cameras`, which reads its
/// own keys), sizes, fps, rgb and version_1_0; appends warnings (missing fps).
void ReadCameraSettings(SettingsReader& reader, Settings* settings, const CameraFactory& cameras);
/// ORBextractor.*
void ReadORBextractorConfig(SettingsReader& reader, ORBextractorConfig* config);

/// ORB-SLAM3 keys read by nobody on purpose (monocular-only system, no viewer,
/// no atlas files): exact keys and prefixes ending in '.'.
const std::vector<std::string>& KnownUnusedKeys();

}  // namespace fwslam
