#include "fwslam/optimization/bundle_adjustment.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <ceres/loss_function.h>
#include <ceres/ordered_groups.h>
#include <ceres/problem.h>

#include "ceres_support.h"
#include "fwslam/core/timer.h"
#include "fwslam/optimization/pose_parameterization.h"
#include "fwslam/optimization/reprojection_error.h"

namespace fwslam {
namespace {

constexpr const char* kProblem = "BundleAdjustmentProblem";

void CheckProblem(const BundleAdjustmentProblem& problem) {
  const PinholeIntrinsics& K = problem.intrinsics;
  if (!(K.fx > 0 && K.fy > 0 && std::isfinite(K.fx) && std::isfinite(K.fy) && std::isfinite(K.cx) &&
        std::isfinite(K.cy))) {
    internal::Fail(kProblem, "intrinsics need finite fx, fy > 0 (got fx=", K.fx, " fy=", K.fy, ")");
  }
  for (size_t k = 0; k < problem.keyframes.size(); ++k) {
    if (!problem.keyframes[k].T_c_w.matrix().allFinite()) {
      internal::Fail(kProblem, "keyframe ", k, " has a non-finite T_c_w");
    }
  }
  for (size_t p = 0; p < problem.points.size(); ++p) {
    if (!problem.points[p].p_w.allFinite()) internal::Fail(kProblem, "point ", p, " is not finite");
  }
  const int num_keyframes = static_cast<int>(problem.keyframes.size());
  const int num_points = static_cast<int>(problem.points.size());
  bool fixed_keyframe_observed = false;
  bool free_point_observed = false;
  for (size_t i = 0; i < problem.observations.size(); ++i) {
    const BAObservation& obs = problem.observations[i];
    if (obs.keyframe < 0 || obs.keyframe >= num_keyframes) {
      internal::Fail(kProblem, "observation ", i, " has keyframe index ", obs.keyframe,
                     " out of range [0, ", num_keyframes, ")");
    }
    if (obs.point < 0 || obs.point >= num_points) {
      internal::Fail(kProblem, "observation ", i, " has point index ", obs.point, " out of range [0, ",
                     num_points, ")");
    }
    if (!obs.pixel.allFinite()) internal::Fail(kProblem, "observation ", i, " has a non-finite pixel");
    if (!(obs.information > 0) || !std::isfinite(obs.information)) {
      internal::Fail(kProblem, "observation ", i, " has information ", obs.information, " (must be > 0)");
    }
    const double depth = (problem.keyframes[obs.keyframe].T_c_w * problem.points[obs.point].p_w).z();
    if (!(depth > 0)) {
      internal::Fail(kProblem, "observation ", i, " has depth ", depth, " (must be > 0) in keyframe ",
                     obs.keyframe);
    }
    fixed_keyframe_observed |= problem.keyframes[obs.keyframe].fixed;
    free_point_observed |= !problem.points[obs.point].fixed;
  }
  if (free_point_observed && !fixed_keyframe_observed) {
    internal::Fail(kProblem, "no observed keyframe is fixed (the caller must fix the gauge)");
  }
}

ceres::SparseLinearAlgebraLibraryType SparseLibrary() {
  return ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ? ceres::SUITE_SPARSE
                                                                               : ceres::EIGEN_SPARSE;
}

// Chooses the linear solver; returns its name for the summary.
std::string ConfigureLinearSolver(const BundleAdjustmentOptions& options, int num_free_keyframes,
                                  int num_free_points, ceres::Solver::Options* solver_options) {
  const bool sparse_available = ceres::IsSparseLinearAlgebraLibraryTypeAvailable(SparseLibrary());
  if (num_free_points == 0) {
    // Nothing to eliminate: a plain normal-equation solve over the poses.
    solver_options->linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    return "DENSE_NORMAL_CHOLESKY";
  }
  if (num_free_keyframes == 0 && sparse_available) {
    // Structure only: the normal equations are block diagonal (3x3 per point).
    solver_options->linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    solver_options->sparse_linear_algebra_library_type = SparseLibrary();
    return "SPARSE_NORMAL_CHOLESKY";
  }
  bool sparse = false;
  switch (options.linear_solver) {
    case BALinearSolver::kAuto:
      sparse = num_free_keyframes > options.dense_schur_max_free_keyframes;
      break;
    case BALinearSolver::kDenseSchur: sparse = false; break;
    case BALinearSolver::kSparseSchur: sparse = true; break;
  }
  if (sparse && sparse_available) {
    solver_options->linear_solver_type = ceres::SPARSE_SCHUR;
    solver_options->sparse_linear_algebra_library_type = SparseLibrary();
    return SparseLibrary() == ceres::SUITE_SPARSE ? "SPARSE_SCHUR (SUITE_SPARSE)"
                                                  : "SPARSE_SCHUR (EIGEN_SPARSE)";
  }
  solver_options->linear_solver_type = ceres::DENSE_SCHUR;
  return "DENSE_SCHUR";
}

}  // namespace

void BundleAdjustmentOptions::Check() const {
  constexpr const char* kWhere = "BundleAdjustmentOptions";
  if (max_iterations < 1) internal::Fail(kWhere, "max_iterations must be >= 1 (got ", max_iterations, ")");
  if (refine_iterations < 0) {
    internal::Fail(kWhere, "refine_iterations must be >= 0 (got ", refine_iterations, ")");
  }
  if (!(chi2_threshold > 0)) internal::Fail(kWhere, "chi2_threshold must be > 0 (got ", chi2_threshold, ")");
  if (!(min_depth >= 0)) internal::Fail(kWhere, "min_depth must be >= 0 (got ", min_depth, ")");
  if (!(function_tolerance >= 0) || !(gradient_tolerance >= 0) || !(parameter_tolerance >= 0)) {
    internal::Fail(kWhere, "tolerances must be >= 0");
  }
  if (!(refine_min_outlier_fraction >= 0 && refine_min_outlier_fraction < 1)) {
    internal::Fail(kWhere, "refine_min_outlier_fraction must be in [0, 1) (got ", refine_min_outlier_fraction, ")");
  }
  if (dense_schur_max_free_keyframes < 0) {
    internal::Fail(kWhere, "dense_schur_max_free_keyframes must be >= 0 (got ",
                   dense_schur_max_free_keyframes, ")");
  }
  if (num_threads < 1) internal::Fail(kWhere, "num_threads must be >= 1 (got ", num_threads, ")");
}

BundleAdjustmentResult BundleAdjustment(const BundleAdjustmentProblem& problem,
                                        const BundleAdjustmentOptions& options) {
  const Timer timer;
  options.Check();
  CheckProblem(problem);
  const size_t num_obs = problem.observations.size();

  std::vector<PoseBlock> poses(problem.keyframes.size());
  for (size_t k = 0; k < poses.size(); ++k) poses[k] = ToPoseBlock(problem.keyframes[k].T_c_w);
  std::vector<Vec3> points(problem.points.size());
  for (size_t p = 0; p < points.size(); ++p) points[p] = problem.points[p].p_w;

  const std::unique_ptr<ceres::Manifold> manifold = MakePoseManifold();
  // One loss shared by every residual; the refine stage swaps the Huber kernel
  // for the plain square.
  ceres::LossFunctionWrapper loss(new ceres::HuberLoss(std::sqrt(options.chi2_threshold)), ceres::TAKE_OWNERSHIP);
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  costs.reserve(num_obs);
  for (const BAObservation& obs : problem.observations) {
    costs.push_back(std::make_unique<ReprojectionError>(problem.intrinsics, obs.pixel, obs.information,
                                                        options.min_depth));
  }

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.disable_all_safety_checks = true;  // CheckProblem validated the input.

  // The observations not in `excluded` (null: all) as a Ceres problem. Points
  // are Schur group 0, poses group 1; fixed blocks are constant, blocks
  // without observations never enter. The refine stage builds a second
  // problem of the inliers: cheaper than Ceres' fast removal, whose hash set
  // every residual of every solve would pay for.
  struct CeresProblem {
    std::unique_ptr<ceres::Problem> problem;
    std::shared_ptr<ceres::ParameterBlockOrdering> ordering;
    std::vector<bool> pose_added, point_added;
    int num_free_keyframes = 0, num_free_points = 0;
  };
  auto build = [&](const std::vector<bool>* excluded) {
    CeresProblem built{std::make_unique<ceres::Problem>(problem_options),
                       std::make_shared<ceres::ParameterBlockOrdering>(),
                       std::vector<bool>(poses.size(), false), std::vector<bool>(points.size(), false)};
    for (size_t i = 0; i < num_obs; ++i) {
      if (excluded != nullptr && (*excluded)[i]) continue;
      const BAObservation& obs = problem.observations[i];
      double* pose = poses[obs.keyframe].data();
      double* point = points[obs.point].data();
      if (!built.pose_added[obs.keyframe]) {
        built.pose_added[obs.keyframe] = true;
        built.problem->AddParameterBlock(pose, kPoseBlockSize, manifold.get());
        if (problem.keyframes[obs.keyframe].fixed) {
          built.problem->SetParameterBlockConstant(pose);
        } else {
          ++built.num_free_keyframes;
        }
        built.ordering->AddElementToGroup(pose, 1);
      }
      if (!built.point_added[obs.point]) {
        built.point_added[obs.point] = true;
        built.problem->AddParameterBlock(point, 3);
        if (problem.points[obs.point].fixed) {
          built.problem->SetParameterBlockConstant(point);
        } else {
          ++built.num_free_points;
        }
        built.ordering->AddElementToGroup(point, 0);
      }
      built.problem->AddResidualBlock(costs[i].get(), &loss, pose, point);
    }
    return built;
  };

  BundleAdjustmentResult result;
  BundleAdjustmentSummary& summary = result.summary;
  CeresProblem ceres_problem = build(nullptr);
  const std::vector<bool> pose_added = ceres_problem.pose_added;
  summary.num_free_keyframes = ceres_problem.num_free_keyframes;
  summary.num_free_points = ceres_problem.num_free_points;
  summary.num_residuals = static_cast<int>(num_obs);

  internal::AbortCallback abort_callback(options.abort);
  auto solve = [&](const CeresProblem& target, int max_iterations) {
    ceres::Solver::Options solver_options = internal::QuietSolverOptions();
    summary.linear_solver = ConfigureLinearSolver(options, target.num_free_keyframes, target.num_free_points,
                                                  &solver_options);
    if (solver_options.linear_solver_type == ceres::DENSE_SCHUR ||
        solver_options.linear_solver_type == ceres::SPARSE_SCHUR) {
      solver_options.linear_solver_ordering = target.ordering;
    }
    solver_options.max_num_iterations = max_iterations;
    solver_options.function_tolerance = options.function_tolerance;
    solver_options.gradient_tolerance = options.gradient_tolerance;
    solver_options.parameter_tolerance = options.parameter_tolerance;
    solver_options.num_threads = options.num_threads;
    solver_options.callbacks.push_back(&abort_callback);
    ceres::Solver::Summary ceres_summary;
    ceres::Solve(solver_options, target.problem.get(), &ceres_summary);
    summary.preprocessor_ms += 1e3 * ceres_summary.preprocessor_time_in_seconds;
    summary.evaluation_ms += 1e3 * (ceres_summary.residual_evaluation_time_in_seconds +
                                    ceres_summary.jacobian_evaluation_time_in_seconds);
    summary.linear_solver_ms += 1e3 * ceres_summary.linear_solver_time_in_seconds;
    summary.iterations += static_cast<int>(ceres_summary.iterations.size()) - 1;
    summary.successful_iterations += ceres_summary.num_successful_steps;
    summary.final_cost = ceres_summary.final_cost;
    summary.termination = ceres_summary.message;
    return ceres_summary.initial_cost;
  };
  const bool has_free_blocks = summary.num_free_keyframes + summary.num_free_points > 0;
  std::vector<SE3> current_poses(poses.size());
  auto classify = [&]() {
    for (size_t k = 0; k < poses.size(); ++k) current_poses[k] = FromPoseBlock(poses[k]);
    result.outliers.assign(num_obs, false);
    for (size_t i = 0; i < num_obs; ++i) {
      const BAObservation& obs = problem.observations[i];
      const ReprojectionCheck check = CheckReprojection(problem.intrinsics, current_poses[obs.keyframe],
                                                        points[obs.point], obs.pixel, obs.information);
      result.outliers[i] = !(check.depth > options.min_depth) || check.chi2 > options.chi2_threshold;
    }
  };

  if (has_free_blocks) {
    summary.initial_cost = solve(ceres_problem, options.max_iterations);
  }
  classify();
  const int num_outliers = static_cast<int>(std::count(result.outliers.begin(), result.outliers.end(), true));
  summary.aborted = abort_callback.Aborted();
  // Without outliers every residual is inside the Huber threshold, where the
  // kernel is the plain square: the refine stage would solve the same problem.
  const bool enough_outliers =
      num_outliers > 0 && num_outliers > options.refine_min_outlier_fraction * static_cast<double>(num_obs);
  if (has_free_blocks && options.refine_iterations > 0 && !summary.aborted && enough_outliers) {
    ceres_problem = build(&result.outliers);  // classify() rewrites the outliers only after the build.
    if (!options.robust_in_refine) loss.Reset(nullptr, ceres::TAKE_OWNERSHIP);
    if (ceres_problem.num_free_keyframes + ceres_problem.num_free_points > 0) {
      solve(ceres_problem, options.refine_iterations);
    }
    classify();
    summary.aborted = abort_callback.Aborted();
  }

  result.T_c_w.resize(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    const bool moved = pose_added[k] && !problem.keyframes[k].fixed;
    result.T_c_w[k] = moved ? FromPoseBlock(poses[k]) : problem.keyframes[k].T_c_w;
  }
  result.p_w = points;
  double sum_sq_pixels = 0.0;
  int num_inliers = 0;
  for (size_t i = 0; i < num_obs; ++i) {
    if (result.outliers[i]) {
      result.outlier_indices.push_back(static_cast<int>(i));
      continue;
    }
    const BAObservation& obs = problem.observations[i];
    const ReprojectionCheck check = CheckReprojection(problem.intrinsics, result.T_c_w[obs.keyframe],
                                                      result.p_w[obs.point], obs.pixel, obs.information);
    sum_sq_pixels += check.pixel_error * check.pixel_error;
    ++num_inliers;
  }
  if (num_inliers > 0) result.rms_pixel_error = std::sqrt(sum_sq_pixels / num_inliers);
  summary.solve_ms = timer.ElapsedMs();
  return result;
}

}  // namespace fwslam
