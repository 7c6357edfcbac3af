#pragma once
// Motion-only pose optimization (ORB-SLAM's PoseOptimization, re-derived): the
// camera pose T_c_w that best explains matched keypoints of fixed map points.
//
// Robust scheme: `num_rounds` rounds of
//   optimize (Huber kernel at sqrt(chi2_threshold), current inliers only)
//   -> classify every observation at the new pose (chi2 > chi2_threshold or
//      depth <= min_depth: outlier; otherwise inlier, so outliers can re-enter)
// which converges to a consistent inlier set even when the initial pose (from
// the motion model) is off; the final round may drop the kernel, as the
// remaining residuals are all within the threshold. A converged round that
// changes no classification ends the scheme early: the later rounds would
// solve the same problem again. chi2 = information * |e|^2
// is chi-square with 2 dof for information = 1/sigma^2 of the keypoint's
// pyramid level, so 5.991 keeps 95 % of the true matches.
//
// The optional rotation prior (the stabilizer's measured inter-frame rotation
// composed with the previous pose) adds r = sqrt(w) Log(R_c_w R_prior^T); it
// fixes the rotation/translation ambiguity of few or distant points.
//
// Use from Tracking: one PoseObservation per matched keypoint (its undistorted
// pixel, 1/sigma^2 of its level, the map point's position), T_c_w from the
// motion model; write back result.T_c_w and mark the matches with
// !result.inliers[i] as outliers. Reentrant: no shared state, so it may run
// while LocalMapping runs a BundleAdjustment in another thread.

#include <vector>

#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_model.h"

namespace fwslam {

struct PoseObservation {
  Vec2 pixel = Vec2::Zero();  ///< Undistorted pixel in the virtual pinhole camera.
  double information = 1.0;   ///< 1/sigma^2 of the keypoint's pyramid level, 1/px^2.
  Vec3 p_w = Vec3::Zero();    ///< Fixed map point, world frame.
};

struct RotationPrior {
  bool enabled = false;
  Mat3 R_c_w = Mat3::Identity();  ///< Expected rotation of the current camera.
  double information = 0.0;       ///< 1/sigma^2 per axis, 1/rad^2 (> 0 when enabled).

  /// Prior from a measured inter-frame rotation R_cur_prev (e.g. the stabilizer's)
  /// and the previous frame's rotation R_prev_w, with standard deviation sigma_rad.
  static RotationPrior FromInterFrame(const Mat3& R_cur_prev, const Mat3& R_prev_w, double sigma_rad);
};

struct PoseOptimizationProblem {
  PinholeIntrinsics intrinsics;
  SE3 T_c_w = SE3::Identity();  ///< Initial estimate; every point must lie in front of it.
  std::vector<PoseObservation> observations;
  RotationPrior rotation_prior;
};

struct PoseOptimizationOptions {
  int num_rounds = 4;            ///< Optimize/classify rounds (ORB-SLAM uses 4).
  int iterations_per_round = 10; ///< Levenberg-Marquardt iterations per round.
  double chi2_threshold = 5.991; ///< Chi-square 2 dof, 95 %: inlier bound on information*|e|^2.
  bool robust_in_final_round = false;  ///< Keep the Huber kernel in the last round.
  double min_depth = 1e-6;       ///< Points closer than this (scene units, camera z) are outliers.
  int min_inliers = 10;          ///< Fewer inliers than this: stop and report failure.
  int num_threads = 1;           ///< Ceres threads (1 gives bit-identical results).
  void Check() const;
};

struct PoseOptimizationResult {
  SE3 T_c_w = SE3::Identity();
  std::vector<bool> inliers;  ///< Per observation, after the last round.
  int num_inliers = 0;
  bool success = false;       ///< num_inliers >= min_inliers.
  int rounds = 0;             ///< Rounds actually solved (fewer when the inlier set settles).
  int iterations = 0;         ///< Solver iterations summed over rounds.
  double final_cost = 0.0;    ///< Ceres cost (0.5 sum rho) of the last round.
  double inlier_chi2 = 0.0;   ///< Sum of chi2 over the final inliers.
  double rms_pixel_error = 0.0;  ///< Of the final inliers, pixels.
};

/// Throws Error on bad options or input (non-positive focal length or
/// information, non-finite values, a point at depth <= 0 in the initial pose:
/// matches found by projection are always in front). Expected outcomes (too
/// few inliers) are reported in the result, never thrown.
PoseOptimizationResult PoseOptimization(const PoseOptimizationProblem& problem,
                                        const PoseOptimizationOptions& options = {});

}  // namespace fwslam
