#pragma once
// RANSAC estimate of the similarity between two keyframes' cameras from map
// points both see (loop closing's geometric verification).
//
// Each correspondence is one 3D point in both camera frames (p1 in camera 1,
// p2 in camera 2, each from its own keyframe's map point, so in that part of
// the map's scale) plus the keypoint each keyframe observes it at. The model
// S_1_2 (p1 = S_1_2 p2) is fit to minimal samples of three correspondences by
// Eigen::umeyama with scaling (closed-form least squares, Umeyama 1991); a
// correspondence is an inlier when S_1_2 p2 reprojects into keyframe 1 and
// S_1_2^-1 p1 into keyframe 2 within the chi-square bound of its keypoint's
// level (the 3D distance would weigh far points too much: their depth is the
// least certain coordinate). The best sample's inliers are re-fit together
// and kept if that does not lose inliers. The sample order comes from a seeded
// std::mt19937_64, so a run is repeatable.

#include <cstdint>
#include <vector>

#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_model.h"
#include "fwslam/geometry/sim3.h"

namespace fwslam {

struct Sim3Correspondence {
  Vec3 p1 = Vec3::Zero();        ///< The point in camera 1 (keyframe 1's estimate).
  Vec3 p2 = Vec3::Zero();        ///< The point in camera 2 (keyframe 2's estimate).
  Vec2 pixel1 = Vec2::Zero();    ///< Undistorted keypoint in keyframe 1.
  Vec2 pixel2 = Vec2::Zero();    ///< Undistorted keypoint in keyframe 2.
  double information1 = 1.0;     ///< 1/sigma^2 of keypoint 1's pyramid level, 1/px^2.
  double information2 = 1.0;
};

struct Sim3RansacOptions {
  /// Upper bound on samples; fewer when the inlier ratio found so far makes
  /// an all-inlier sample likely enough (confidence).
  int max_iterations = 300;
  double confidence = 0.99;
  /// Inlier bound on information * |e|^2 in each keyframe (chi-square 2 dof,
  /// 99 %: ORB-SLAM's 9.21; the two maps are drifted copies, so a little
  /// looser than tracking's 95 %).
  double chi2_threshold = 9.21;
  /// A model needs this many inliers to be returned (ORB-SLAM: 20).
  int min_inliers = 20;
  std::uint64_t seed = 0;
  void Check() const;
};

struct Sim3RansacResult {
  bool success = false;      ///< num_inliers >= min_inliers.
  Sim3 S_1_2;                ///< p1 = S_1_2 p2.
  std::vector<bool> inliers; ///< Per correspondence.
  int num_inliers = 0;
  int iterations = 0;        ///< Samples drawn.
};

/// Correspondences of S_1_2 (as above) that reproject within the bound in both keyframes.
std::vector<bool> Sim3Inliers(const Sim3& S_1_2, const std::vector<Sim3Correspondence>& correspondences,
                              const PinholeIntrinsics& intrinsics1, const PinholeIntrinsics& intrinsics2,
                              double chi2_threshold);

/// Throws Error on bad options. Fewer than three correspondences, or no model
/// with min_inliers, is a result with success = false.
Sim3RansacResult EstimateSim3Ransac(const std::vector<Sim3Correspondence>& correspondences,
                                    const PinholeIntrinsics& intrinsics1, const PinholeIntrinsics& intrinsics2,
                                    const Sim3RansacOptions& options = {});

}  // namespace fwslam
