#include "fwslam/io/settings.h"

#include <limits>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/geometry/kannala_brandt_camera.h"
#include "fwslam/io/preprocess_settings.h"

namespace fwslam {
namespace {

// ORBextractor bounds: FAST thresholds are 8-bit intensity differences; more
// than 16 pyramid levels at scale 1.2 shrink a 1080p image below 100 px.
constexpr int kMaxFeatures = 1000000;
constexpr double kMaxScaleFactor = 2.0;
constexpr int kMaxLevels = 16;
constexpr int kMaxFastThreshold = 255;

std::string Describe(const CameraModel& camera) {
  std::ostringstream out;
  const PinholeIntrinsics& k = camera.Intrinsics();
  out << camera.Name() << " " << camera.width << "x" << camera.height << " fx=" << k.fx
      << " fy=" << k.fy << " cx=" << k.cx << " cy=" << k.cy;
  if (const auto* radtan = dynamic_cast<const PinholeRadTanCamera*>(&camera)) {
    const auto& d = radtan->Coefficients();
    out << " k1=" << d.k1 << " k2=" << d.k2 << " p1=" << d.p1 << " p2=" << d.p2 << " k3=" << d.k3;
  } else if (const auto* fisheye = dynamic_cast<const KannalaBrandt8Camera*>(&camera)) {
    const auto& d = fisheye->Coefficients();
    out << " k1=" << d.k1 << " k2=" << d.k2 << " k3=" << d.k3 << " k4=" << d.k4;
  }
  return out.str();
}

}  // namespace

const std::vector<std::string>& KnownUnusedKeys() {
  static const std::vector<std::string> keys = {
      "Viewer.",                   // Pangolin viewer layout: we have no viewer.
      "System.LoadAtlasFromFile",  // Atlas persistence: not supported.
      "System.SaveAtlasToFile",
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
    loop_closing.Check();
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

void ReadORBextractorConfig(SettingsReader& reader, ORBextractorConfig* config) {
  reader.Read("ORBextractor.nFeatures", &config->num_features, 1, kMaxFeatures);
  double scale_factor = config->scale_factor;
  if (reader.Read("ORBextractor.scaleFactor", &scale_factor, 1.0, kMaxScaleFactor)) {
    if (scale_factor > 1.0) {
      config->scale_factor = scale_factor;
    } else {
      reader.AddError("ORBextractor.scaleFactor", "value 1 must be > 1");
    }
  }
  reader.Read("ORBextractor.nLevels", &config->num_levels, 1, kMaxLevels);
  const bool has_initial =
      reader.Read("ORBextractor.iniThFAST", &config->initial_fast_threshold, 1, kMaxFastThreshold);
  const bool has_min =
      reader.Read("ORBextractor.minThFAST", &config->min_fast_threshold, 1, kMaxFastThreshold);
  if ((has_initial || has_min) && config->min_fast_threshold > config->initial_fast_threshold) {
    reader.AddError("ORBextractor.minThFAST",
                    "value " + std::to_string(config->min_fast_threshold) +
                        " must be <= ORBextractor.iniThFAST (" +
                        std::to_string(config->initial_fast_threshold) + ")");
  }
}

void ReadSystemConfig(SettingsReader& reader, SystemConfig* config) {
  reader.Read("System.deterministic", &config->deterministic);
  reader.Read("System.seed", &config->seed, 0, std::numeric_limits<int>::max());
  reader.Read("System.useStabilizerRotationPrior", &config->use_stabilizer_rotation_prior);
  reader.Read("System.pipelinePreprocessing", &config->pipeline_preprocessing);
  reader.Read("System.liveCamera", &config->live_camera);
  reader.Read("System.backgroundThreadNice", &config->background_thread_nice, 0, 19);
  reader.Read("System.pipelineExtraction", &config->pipeline_extraction);
}

void ReadLoopClosingOptions(SettingsReader& reader, LoopClosingOptions* options) {
  constexpr int kMaxCount = 100000;
  reader.Read("LoopClosing.enable", &options->enable);
  reader.Read("LoopClosing.minMapKeyFrames", &options->min_map_keyframes, 3, kMaxCount);
  reader.Read("LoopClosing.minKeyFramesSinceLoop", &options->min_keyframes_since_loop, 0, kMaxCount);
  reader.Read("LoopClosing.consistentKeyFrames", &options->consistent_keyframes, 1, 100);
  double ratio = options->bow_nn_ratio;
  if (reader.Read("LoopClosing.bowNNRatio", &ratio, 0.0, 1.0)) {
    if (ratio > 0) {
      options->bow_nn_ratio = ratio;
    } else {
      reader.AddError("LoopClosing.bowNNRatio", "value 0 must be in (0, 1]");
    }
  }
  reader.Read("LoopClosing.minBowMatches", &options->min_bow_matches, 3, kMaxCount);
  reader.Read("LoopClosing.verifyCovisibles", &options->verify_covisibles, 0, 1000);
  reader.Read("LoopClosing.ransacIterations", &options->ransac_iterations, 1, kMaxCount);
  reader.Read("LoopClosing.chi2Threshold", &options->chi2_threshold, 1e-6, 1e6);
  reader.Read("LoopClosing.minPnPInliers", &options->min_pnp_inliers, 4, kMaxCount);
  if (options->min_pnp_inliers > options->min_bow_matches) {
    reader.AddError("LoopClosing.minPnPInliers", "must be <= LoopClosing.minBowMatches (" +
                                                     std::to_string(options->min_bow_matches) + ")");
  }
  reader.Read("LoopClosing.minScalePairs", &options->min_scale_pairs, 1, kMaxCount);
  reader.Read("LoopClosing.searchRadiusFactor", &options->search_radius_factor, 1e-3, 1e3);
  reader.Read("LoopClosing.minTotalMatches", &options->min_total_matches, 3, kMaxCount);
  if (options->min_total_matches < options->min_pnp_inliers) {
    reader.AddError("LoopClosing.minTotalMatches", "must be >= LoopClosing.minPnPInliers (" +
                                                       std::to_string(options->min_pnp_inliers) + ")");
  }
  reader.Read("LoopClosing.covisibleChecks", &options->covisible_checks, 0, 1000);
  reader.Read("LoopClosing.covisibleMinMatches", &options->covisible_min_matches, 1, kMaxCount);
  reader.Read("LoopClosing.maxDriftRatio", &options->max_drift_ratio, 1e-6, 1e6);
  reader.Read("LoopClosing.fuseRadiusFactor", &options->fuse_radius_factor, 1e-3, 1e3);
  reader.Read("LoopClosing.essentialMinWeight", &options->essential_min_weight, 1, kMaxCount);
  reader.Read("LoopClosing.poseGraphIterations", &options->pose_graph_iterations, 1, 1000);
  reader.Read("LoopClosing.globalBA", &options->global_ba);
  reader.Read("LoopClosing.globalBAIterations", &options->global_ba_iterations, 1, 1000);
}

Settings LoadSettings(const std::string& path) {
  SettingsReader reader(path);
  Settings settings;
  settings.path = path;
  ReadCameraSettings(reader, &settings);
  ReadORBextractorConfig(reader, &settings.orb);
  ReadSystemConfig(reader, &settings.system);
  ReadLoopClosingOptions(reader, &settings.loop_closing);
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
    settings.warnings.push_back(path + ": unknown key '" + key + "' is ignored");
  }
  // The readers enforce the same bounds as Check(); this guards their agreement.
  settings.Check();
  return settings;
}

std::string DescribeSettings(const Settings& settings) {
  std::ostringstream out;
  out << "settings " << settings.path << " ("
      << (settings.version_1_0 ? "File.version 1.0" : "old key style") << ")\n";
  out << "  camera: " << (settings.camera ? Describe(*settings.camera) : "none") << "\n";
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
  out << DescribePreprocessorConfig(settings.preprocess);
  for (const auto& warning : settings.warnings) out << "  warning: " << warning << "\n";
  return out.str();
}

}  // namespace fwslam
