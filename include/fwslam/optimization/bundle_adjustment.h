#pragma once
// Bundle adjustment of keyframe poses and map points (local BA of LocalMapping,
// full BA of the initial two-view map), on plain data the SLAM fills from the
// map and writes back from.
//
// Gauge: the caller fixes it. Local BA fixes the keyframes outside the local
// window that see local points (ORB-SLAM's fixed cameras); a full BA of the
// initial map fixes the first keyframe, and the caller then sets the scale by
// the median depth. A problem without any fixed keyframe is rejected.
//
// Solve: Levenberg-Marquardt with the Huber kernel at sqrt(chi2_threshold) on
// the whitened residual; Schur complement with the points eliminated first
// (points group 0, poses group 1). kAuto picks DENSE_SCHUR while the reduced
// camera system is small (<= dense_schur_max_free_keyframes free poses) and
// SPARSE_SCHUR with SuiteSparse beyond (Eigen's sparse Cholesky if Ceres lacks
// SuiteSparse). After the solve every observation is classified (chi2 >
// chi2_threshold or depth <= min_depth: outlier); when there are outliers and
// refine_iterations > 0 they are removed and the inliers re-solved without the
// kernel, like ORB-SLAM's second local-BA stage (with no outliers every
// residual is already inside the kernel's quadratic zone, so the stage is
// skipped, as it is with fewer than refine_min_outlier_fraction of them). The
// caller erases the reported outliers from the map.
//
// Use from LocalMapping: keyframes = the local window (free) plus the
// keyframes that see local points but are not in the window (fixed); points =
// the local map points; one observation per (keyframe, point) measurement.
// Pass options.abort = &abort_ba_ (set when a new keyframe is queued) and,
// in deterministic mode, num_threads = 1. Write result.T_c_w / result.p_w
// back under the map mutex and erase result.outlier_indices.

#include <atomic>
#include <string>
#include <vector>

#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_model.h"

namespace fwslam {

struct BAKeyFrame {
  SE3 T_c_w = SE3::Identity();
  bool fixed = false;
};

struct BAPoint {
  Vec3 p_w = Vec3::Zero();
  bool fixed = false;
};

struct BAObservation {
  int keyframe = -1;          ///< Index into BundleAdjustmentProblem::keyframes.
  int point = -1;             ///< Index into BundleAdjustmentProblem::points.
  Vec2 pixel = Vec2::Zero();  ///< Undistorted pixel in the virtual pinhole camera.
  double information = 1.0;   ///< 1/sigma^2 of the keypoint's pyramid level, 1/px^2.
};

struct BundleAdjustmentProblem {
  PinholeIntrinsics intrinsics;
  std::vector<BAKeyFrame> keyframes;
  std::vector<BAPoint> points;
  std::vector<BAObservation> observations;
};

enum class BALinearSolver { kAuto, kDenseSchur, kSparseSchur };

struct BundleAdjustmentOptions {
  /// LM iterations of the first (robust) solve. 5 + 5 matched 20 + 20 in
  /// accuracy on the benchmark's local BA (fw_bench_optimization); a full BA
  /// of the initial map can afford 20.
  int max_iterations = 5;
  int refine_iterations = 5;      ///< LM iterations after removing outliers; 0 skips the stage.
  /// The refine stage runs only when more than this fraction of the
  /// observations are outliers. Under the Huber kernel an outlier pulls no
  /// harder than an inlier at the threshold, so a few in ten thousand move the
  /// solution by less than the noise, and the second solve (Ceres
  /// preprocessing again, most of local BA's cost) buys nothing. 0: refine
  /// whenever there is an outlier.
  double refine_min_outlier_fraction = 0.0;
  bool robust_in_refine = false;  ///< Keep the Huber kernel in the refine stage.
  double chi2_threshold = 5.991;  ///< Chi-square 2 dof, 95 %: inlier bound on information*|e|^2.
  double min_depth = 1e-6;        ///< Observations closer than this (camera z, scene units) are outliers.
  double function_tolerance = 1e-6;   ///< Ceres: stop when the relative cost decrease is below.
  double gradient_tolerance = 1e-10;  ///< Ceres: stop on a small max-norm gradient.
  double parameter_tolerance = 1e-8;  ///< Ceres: stop on a small relative step.
  BALinearSolver linear_solver = BALinearSolver::kAuto;
  int dense_schur_max_free_keyframes = 40;  ///< kAuto: DENSE_SCHUR up to this many free poses.
  int num_threads = 1;            ///< Ceres threads; 1 gives bit-identical results run to run.
  /// Checked after every iteration; when set the solve stops, keeping the
  /// progress so far, and the refine stage is skipped. Not owned; may be null.
  const std::atomic<bool>* abort = nullptr;
  void Check() const;
};

struct BundleAdjustmentSummary {
  double initial_cost = 0.0;   ///< Ceres cost (0.5 sum rho) before the first solve.
  double final_cost = 0.0;     ///< Ceres cost after the last solve.
  int iterations = 0;          ///< LM iterations over both stages.
  int successful_iterations = 0;
  double solve_ms = 0.0;       ///< Wall time of the whole call.
  double preprocessor_ms = 0.0;     ///< Ceres' preprocessing (ordering, structure), both stages.
  double evaluation_ms = 0.0;       ///< Ceres' residual and Jacobian evaluation, both stages.
  double linear_solver_ms = 0.0;    ///< Ceres' linear solves (Schur elimination + reduced system).
  std::string linear_solver;   ///< e.g. "SPARSE_SCHUR (SUITE_SPARSE)".
  std::string termination;     ///< Ceres' message of the last solve.
  bool aborted = false;        ///< Stopped by the abort flag.
  int num_free_keyframes = 0;
  int num_free_points = 0;
  int num_residuals = 0;       ///< Observations in the first solve (2 residuals each).
};

struct BundleAdjustmentResult {
  std::vector<SE3> T_c_w;       ///< Per keyframe (fixed and unobserved ones unchanged).
  std::vector<Vec3> p_w;        ///< Per point (fixed and unobserved ones unchanged).
  std::vector<bool> outliers;   ///< Per observation, after the final solve.
  std::vector<int> outlier_indices;  ///< Indices of the outlier observations, ascending.
  double rms_pixel_error = 0.0;      ///< Of the inlier observations, pixels.
  BundleAdjustmentSummary summary;
};

/// Throws Error on bad options or input: an observation's keyframe or point
/// index out of range, non-positive information, non-finite values, a point at
/// depth <= 0 in an observing keyframe (the projection is undefined there;
/// callers drop such observations first, they could only be outliers), or no
/// fixed keyframe while points are free.
BundleAdjustmentResult BundleAdjustment(const BundleAdjustmentProblem& problem,
                                        const BundleAdjustmentOptions& options = {});

}  // namespace fwslam
