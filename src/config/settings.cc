#include "fwslam/config/settings.h"

#include <sstream>

#include <opencv2/imgproc.hpp>

#include "fwslam/config/preprocess_settings.h"
#include "fwslam/config/section_reader.h"
#include "fwslam/core/error.h"
#include "fwslam/core/quoted.h"

namespace fwslam {

const std::vector<std::string>& KnownUnusedKeys() {
  static const std::vector<std::string> keys = {
      "Viewer.",                   // Pangolin viewer layout: we have no viewer.
      "System.thFarPoints",        // Far-point culling of stereo/RGB-D tracking.
      "Camera2.",                  // Second camera of stereo rigs.
      "Camera.bf",                 // Stereo baseline times focal length.
      "Camera.lappingBegin",       // Stereo fisheye overlap (old style).
      "Camera.lappingEnd",
      "Camera.lappingBegin2",
      "Camera.lappingEnd2",
      "Camera1.overlappingBegin",  // Stereo fisheye overlap (File.version 1.0).
      "Camera1.overlappingEnd",
      "Stereo.",
      "ThDepth",                   // Stereo/RGB-D close/far point threshold.
      "DepthMapFactor",            // RGB-D depth scale.
      "RGBD.",
      "LEFT.",                     // Stereo rectification matrices.
      "RIGHT.",
      "Tlr",                       // Stereo extrinsics (old style).
      "Trl",
      "Tbc",                       // Camera-IMU extrinsics (old style).
      "IMU.",                      // Inertial noise model: monocular only here.
      "InsertKFsWhenLost",         // Inertial keyframe policy.
  };
  return keys;
}

void Settings::Check() const {
  const std::string& where = path.empty() ? std::string("settings") : path;
  if (!camera) ThrowInputError(where, "no camera model");
  if (input_width <= 0 || input_height <= 0 || width <= 0 || height <= 0) {
    ThrowInputError(where, "image sizes must be positive");
  }
  if (camera->width != width || camera->height != height) {
    ThrowInputError(where, "camera model is " + std::to_string(camera->width) + "x" +
                               std::to_string(camera->height) + " but the working size is " +
                               std::to_string(width) + "x" + std::to_string(height));
  }
  if (!(fps > 0)) ThrowInputError(where, "Camera.fps must be positive");
  try {
    orb.Check();
    system.Check();
    tracking.Check();
    mapping.Check();
    loop_closing.Check();
    merging.Check();
    matcher.Check();
    preprocess.Check();
  } catch (const Error& e) {
    ThrowInputError(where, e.what());
  }
}

cv::Mat Settings::ToWorkingSize(const cv::Mat& image) const {
  if (image.cols != input_width || image.rows != input_height) {
    ThrowInputError(path, "frame is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                              " but Camera.width x Camera.height is " + std::to_string(input_width) +
                              "x" + std::to_string(input_height));
  }
  if (!NeedsResize()) return image;
  cv::Mat resized;
  const bool shrink = width * height < input_width * input_height;
  cv::resize(image, resized, cv::Size(width, height), 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  return resized;
}

void ReadORBextractorConfig(SettingsReader& reader, ORBextractorConfig* o) {
  SectionReader(reader, o)
      .Read("ORBextractor.nFeatures", &o->num_features)
      .Read("ORBextractor.scaleFactor", &o->scale_factor)
      .Read("ORBextractor.nLevels", &o->num_levels)
      .Read("ORBextractor.iniThFAST", &o->initial_fast_threshold)
      .Read("ORBextractor.minThFAST", &o->min_fast_threshold)
      .Finish();
}

Settings LoadSettings(const std::string& path, const CameraFactory& cameras) {
  SettingsReader reader(path);
  Settings settings;
  settings.path = path;
  ReadCameraSettings(reader, &settings, cameras);
  ReadORBextractorConfig(reader, &settings.orb);
  ReadSystemConfig(reader, &settings.system);
  ReadLoopClosingOptions(reader, &settings.loop_closing);
  ReadMapMergingOptions(reader, &settings.merging);
  ReadTrackingOptions(reader, &settings.tracking);
  ReadLocalMappingOptions(reader, &settings.mapping);
  ReadORBmatcherOptions(reader, &settings.matcher);
  ReadPreprocessorConfig(reader, &settings.preprocess);

  for (const auto& key : KnownUnusedKeys()) {
    if (key.back() == '.') {
      reader.IgnorePrefix(key);
    } else {
      reader.Ignore(key);
    }
  }
  reader.ThrowIfErrors();
  for (const auto& key : reader.UnknownKeys()) {
    settings.warnings.push_back(path + ": unknown key '" + Quoted(key) + "' is ignored");
  }
  // The section readers judged each value by the same Problems() as Check();
  // this catches what only the whole shows (the camera's size).
  settings.Check();
  return settings;
}

std::string DescribeSettings(const Settings& settings) {
  std::ostringstream out;
  out << "settings " << settings.path << " ("
      << (settings.version_1_0 ? "File.version 1.0" : "old key style") << ")\n";
  out << "  camera: " << (settings.camera ? settings.camera->Describe() : "none") << "\n";
  if (settings.NeedsResize()) {
    out << "  resize: " << settings.input_width << "x" << settings.input_height << " -> "
        << settings.width << "x" << settings.height << "\n";
  }
  out << "  fps: " << settings.fps << ", RGB: " << settings.rgb << "\n";
  const auto& orb = settings.orb;
  out << "  ORBextractor: nFeatures=" << orb.num_features << " scaleFactor=" << orb.scale_factor
      << " nLevels=" << orb.num_levels << " iniThFAST=" << orb.initial_fast_threshold
      << " minThFAST=" << orb.min_fast_threshold << "\n";
  const auto& system = settings.system;
  out << "  System: deterministic=" << system.deterministic << " seed=" << system.seed
      << " useStabilizerRotationPrior=" << system.use_stabilizer_rotation_prior
      << " pipelinePreprocessing=" << system.pipeline_preprocessing
      << " pipelineExtraction=" << system.pipeline_extraction
      << " liveCamera=" << system.live_camera << " backgroundThreadNice=" << system.background_thread_nice
      << "\n";
  const LoopClosingOptions& loop = settings.loop_closing;
  out << "  LoopClosing: enable=" << loop.enable << " minMapKeyFrames=" << loop.min_map_keyframes
      << " minKeyFramesSinceLoop=" << loop.min_keyframes_since_loop
      << " consistentKeyFrames=" << loop.consistent_keyframes << " bowNNRatio=" << loop.bow_nn_ratio
      << " minBowMatches=" << loop.min_bow_matches << " verifyCovisibles=" << loop.verify_covisibles
      << " ransacIterations=" << loop.ransac_iterations << " chi2Threshold=" << loop.chi2_threshold
      << " minPnPInliers=" << loop.min_pnp_inliers << " minScalePairs=" << loop.min_scale_pairs
      << " searchRadiusFactor=" << loop.search_radius_factor
      << " minTotalMatches=" << loop.min_total_matches << " covisibleChecks=" << loop.covisible_checks
      << " covisibleMinMatches=" << loop.covisible_min_matches << " maxDriftRatio=" << loop.max_drift_ratio
      << " fuseRadiusFactor=" << loop.fuse_radius_factor
      << " essentialMinWeight=" << loop.essential_min_weight
      << " poseGraphIterations=" << loop.pose_graph_iterations << " globalBA=" << loop.global_ba
      << " globalBAIterations=" << loop.global_ba_iterations << "\n";
  out << DescribeMapMergingOptions(settings.merging);
  out << DescribeTrackingOptions(settings.tracking) << DescribeLocalMappingOptions(settings.mapping)
      << DescribeORBmatcherOptions(settings.matcher);
  out << DescribePreprocessorConfig(settings.preprocess);
  for (const auto& warning : settings.warnings) out << "  warning: " << warning << "\n";
  return out.str();
}

}  // namespace fwslam
