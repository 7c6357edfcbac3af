#pragma once
// Synthetic scenes for the optimization tests and benchmark: keyframes along a
// straight flight line, points in their viewing frusta, noisy observations at
// random pyramid levels and optional gross outliers. Fixed seeds make every
// scene reproducible (std::mt19937_64 with libstdc++'s distributions).

#include <cstdint>
#include <random>
#include <vector>

#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_model.h"
#include "fwslam/optimization/bundle_adjustment.h"
#include "fwslam/optimization/pose_optimization.h"

namespace fwslam {

struct SyntheticSceneOptions {
  PinholeIntrinsics intrinsics{500.0, 500.0, 319.5, 239.5};  ///< Virtual pinhole camera, pixels.
  int width = 640;                 ///< Image size, pixels.
  int height = 480;
  int num_keyframes = 10;
  int num_points = 1000;
  double keyframe_spacing = 0.5;   ///< Distance between consecutive keyframes along x, metres.
  double rotation_jitter_deg = 2.0;  ///< Std. dev. of each keyframe's random rotation, degrees.
  double depth_min = 5.0;          ///< Depth range of the points in their source keyframe, metres.
  double depth_max = 15.0;
  double pixel_noise = 0.5;        ///< Std. dev. of the pixel noise at level 0, pixels.
  int num_levels = 1;              ///< Pyramid levels drawn uniformly per observation.
  double scale_factor = 1.2;       ///< Pyramid scale: noise sigma and 1/sqrt(information) grow by it.
  double outlier_fraction = 0.0;   ///< Observations replaced by a uniformly random pixel.
  double border = 10.0;            ///< Observations closer than this to the image border are dropped, px.
  std::uint64_t seed = 1;
};

struct SyntheticObservation {
  int keyframe = 0;
  int point = 0;
  Vec2 pixel = Vec2::Zero();   ///< Noisy (or gross-outlier) pixel.
  double information = 1.0;    ///< 1 / scale_factor^(2 level).
  int level = 0;
  bool outlier = false;        ///< A gross outlier injected by the generator.
};

struct SyntheticScene {
  PinholeIntrinsics intrinsics;
  int width = 0;
  int height = 0;
  std::vector<SE3> T_c_w;  ///< Ground-truth keyframe poses.
  std::vector<Vec3> p_w;   ///< Ground-truth points.
  std::vector<SyntheticObservation> observations;
};

SyntheticScene MakeSyntheticScene(const SyntheticSceneOptions& options);

/// T_c_w with a random rotation (each axis N(0, rotation_sigma_rad)) and
/// translation (each axis N(0, translation_sigma)) applied in the camera frame.
SE3 PerturbPose(const SE3& T_c_w, double rotation_sigma_rad, double translation_sigma, std::mt19937_64* rng);

/// The bundle-adjustment problem of the scene at ground truth (callers perturb it).
BundleAdjustmentProblem MakeBundleAdjustmentProblem(const SyntheticScene& scene);

/// Motion-only problem of one keyframe at its ground-truth pose, with its
/// observations in scene order.
PoseOptimizationProblem MakePoseOptimizationProblem(const SyntheticScene& scene, int keyframe);

/// Rotation angle between two rotations, degrees.
double RotationErrorDeg(const Mat3& R_a, const Mat3& R_b);

}  // namespace fwslam
