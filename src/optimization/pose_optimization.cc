#include "fwslam/optimization/pose_optimization.h"

#include <cmath>
#include <memory>

#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include "ceres_support.h"
#include "fwslam/optimization/pose_parameterization.h"
#include "fwslam/optimization/reprojection_error.h"

namespace fwslam {
namespace {

constexpr const char* kProblem = "PoseOptimizationProblem";

void CheckProblem(const PoseOptimizationProblem& problem) {
  const PinholeIntrinsics& K = problem.intrinsics;
  if (!(K.fx > 0 && K.fy > 0 && std::isfinite(K.fx) && std::isfinite(K.fy) && std::isfinite(K.cx) &&
        std::isfinite(K.cy))) {
    internal::Fail(kProblem, "intrinsics need finite fx, fy > 0 (got fx=", K.fx, " fy=", K.fy, ")");
  }
  if (!problem.T_c_w.matrix().allFinite()) internal::Fail(kProblem, "initial T_c_w is not finite");
  for (size_t i = 0; i < problem.observations.size(); ++i) {
    const PoseObservation& obs = problem.observations[i];
    if (!obs.pixel.allFinite() || !obs.p_w.allFinite()) {
      internal::Fail(kProblem, "observation ", i, " has a non-finite pixel or point");
    }
    if (!(obs.information > 0) || !std::isfinite(obs.information)) {
      internal::Fail(kProblem, "observation ", i, " has information ", obs.information, " (must be > 0)");
    }
    const double depth = (problem.T_c_w * obs.p_w).z();
    if (!(depth > 0)) {
      internal::Fail(kProblem, "observation ", i, " has depth ", depth, " (must be > 0) in the initial pose");
    }
  }
  const RotationPrior& prior = problem.rotation_prior;
  if (prior.enabled && (!(prior.information > 0) || !std::isfinite(prior.information) ||
                        !prior.R_c_w.allFinite())) {
    internal::Fail(kProblem, "rotation prior needs a finite R_c_w and information > 0 (got ",
                   prior.information, ")");
  }
}

}  // namespace

RotationPrior RotationPrior::FromInterFrame(const Mat3& R_cur_prev, const Mat3& R_prev_w,
                                            double sigma_rad) {
  if (!(sigma_rad > 0)) internal::Fail("RotationPrior", "sigma_rad must be > 0 (got ", sigma_rad, ")");
  RotationPrior prior;
  prior.enabled = true;
  prior.R_c_w = R_cur_prev * R_prev_w;
  prior.information = 1.0 / (sigma_rad * sigma_rad);
  return prior;
}

void PoseOptimizationOptions::Check() const {
  constexpr const char* kWhere = "PoseOptimizationOptions";
  if (num_rounds < 1) internal::Fail(kWhere, "num_rounds must be >= 1 (got ", num_rounds, ")");
  if (iterations_per_round < 1) {
    internal::Fail(kWhere, "iterations_per_round must be >= 1 (got ", iterations_per_round, ")");
  }
  if (!(chi2_threshold > 0)) internal::Fail(kWhere, "chi2_threshold must be > 0 (got ", chi2_threshold, ")");
  if (!(min_depth >= 0)) internal::Fail(kWhere, "min_depth must be >= 0 (got ", min_depth, ")");
  if (min_inliers < 0) internal::Fail(kWhere, "min_inliers must be >= 0 (got ", min_inliers, ")");
  if (num_threads < 1) internal::Fail(kWhere, "num_threads must be >= 1 (got ", num_threads, ")");
}

PoseOptimizationResult PoseOptimization(const PoseOptimizationProblem& problem,
                                        const PoseOptimizationOptions& options) {
  options.Check();
  CheckProblem(problem);
  const size_t n = problem.observations.size();

  // Cost functions live here; the problem only borrows them.
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  costs.reserve(n);
  for (const PoseObservation& obs : problem.observations) {
    costs.push_back(std::make_unique<PoseOnlyReprojectionError>(
        problem.intrinsics, obs.pixel, obs.information, obs.p_w, options.min_depth));
  }
  std::unique_ptr<ceres::CostFunction> prior_cost;
  if (problem.rotation_prior.enabled) {
    prior_cost = MakeRotationPriorCost(problem.rotation_prior.R_c_w, problem.rotation_prior.information);
  }
  const std::unique_ptr<ceres::Manifold> manifold = MakePoseManifold();
  // One problem for all rounds: observations leave and re-enter it as their
  // classification changes, and the kernel is switched off in O(1) for the
  // final round.
  ceres::LossFunctionWrapper loss(new ceres::HuberLoss(std::sqrt(options.chi2_threshold)), ceres::TAKE_OWNERSHIP);
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.enable_fast_removal = true;
  problem_options.disable_all_safety_checks = true;  // CheckProblem validated the input.
  ceres::Problem ceres_problem(problem_options);

  PoseOptimizationResult result;
  result.inliers.assign(n, true);
  result.num_inliers = static_cast<int>(n);
  PoseBlock pose = ToPoseBlock(problem.T_c_w);
  ceres_problem.AddParameterBlock(pose.data(), kPoseBlockSize, manifold.get());
  std::vector<ceres::ResidualBlockId> residual_ids(n, nullptr);
  if (prior_cost) ceres_problem.AddResidualBlock(prior_cost.get(), nullptr, pose.data());

  ceres::Solver::Options solver_options = internal::QuietSolverOptions();
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;  // 6 unknowns.
  solver_options.max_num_iterations = options.iterations_per_round;
  solver_options.num_threads = options.num_threads;

  for (int round = 0; round < options.num_rounds; ++round) {
    if (result.num_inliers < options.min_inliers) break;
    for (size_t i = 0; i < n; ++i) {
      if (result.inliers[i] && residual_ids[i] == nullptr) {
        residual_ids[i] = ceres_problem.AddResidualBlock(costs[i].get(), &loss, pose.data());
      } else if (!result.inliers[i] && residual_ids[i] != nullptr) {
        ceres_problem.RemoveResidualBlock(residual_ids[i]);
        residual_ids[i] = nullptr;
      }
    }
    if (round + 1 == options.num_rounds && !options.robust_in_final_round) {
      loss.Reset(nullptr, ceres::TAKE_OWNERSHIP);
    }

    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &ceres_problem, &summary);
    ++result.rounds;
    result.iterations += static_cast<int>(summary.iterations.size()) - 1;
    result.final_cost = summary.final_cost;

    // Classify every observation at the new pose; outliers may re-enter.
    const SE3 T_c_w = FromPoseBlock(pose);
    result.num_inliers = 0;
    bool changed = false;
    for (size_t i = 0; i < n; ++i) {
      const PoseObservation& obs = problem.observations[i];
      const ReprojectionCheck check =
          CheckReprojection(problem.intrinsics, T_c_w, obs.p_w, obs.pixel, obs.information);
      const bool inlier = check.depth > options.min_depth && check.chi2 <= options.chi2_threshold;
      changed |= inlier != result.inliers[i];
      result.inliers[i] = inlier;
      result.num_inliers += inlier ? 1 : 0;
    }
    // A converged round that changed no flag makes the remaining rounds
    // no-ops: the same residuals, all inside the kernel's quadratic zone
    // (chi2 <= threshold), so dropping the kernel changes nothing either.
    if (!changed && summary.termination_type == ceres::CONVERGENCE) break;
  }

  result.T_c_w = FromPoseBlock(pose);
  result.success = result.num_inliers >= options.min_inliers;
  double sum_sq_pixels = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (!result.inliers[i]) continue;
    const PoseObservation& obs = problem.observations[i];
    const ReprojectionCheck check =
        CheckReprojection(problem.intrinsics, result.T_c_w, obs.p_w, obs.pixel, obs.information);
    result.inlier_chi2 += check.chi2;
    sum_sq_pixels += check.pixel_error * check.pixel_error;
  }
  if (result.num_inliers > 0) result.rms_pixel_error = std::sqrt(sum_sq_pixels / result.num_inliers);
  return result;
}

}  // namespace fwslam
