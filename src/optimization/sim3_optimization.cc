#include "fwslam/optimization/sim3_optimization.h"

#include <cmath>

#include <ceres/autodiff_cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include "ceres_support.h"
#include "fwslam/optimization/sim3_parameterization.h"

namespace fwslam {
namespace {

constexpr const char* kWhere = "RefineSim3";

/// Both reprojections of one correspondence under S_1_2 (see the header).
struct Sim3ReprojectionCost {
  Sim3Correspondence c;
  PinholeIntrinsics K1;
  PinholeIntrinsics K2;

  template <typename T>
  static bool Project(const PinholeIntrinsics& K, const Eigen::Matrix<T, 3, 1>& p, const Vec2& pixel,
                      double information, T* residual) {
    if (!(p.z() > T(0))) return false;  // An infeasible step for Ceres.
    const T w = T(std::sqrt(information));
    residual[0] = w * (T(K.fx) * p.x() / p.z() + T(K.cx) - T(pixel.x()));
    residual[1] = w * (T(K.fy) * p.y() / p.z() + T(K.cy) - T(pixel.y()));
    return true;
  }

  template <typename T>
  bool operator()(const T* block, T* residual) const {
    const Sim3View<T> S_1_2 = Sim3View<T>::Read(block);
    return Project(K1, S_1_2.Apply(c.p2.cast<T>()), c.pixel1, c.information1, residual) &&
           Project(K2, S_1_2.Inverse().Apply(c.p1.cast<T>()), c.pixel2, c.information2, residual + 2);
  }
};

double Solve(ceres::Problem& problem, int iterations) {
  ceres::Solver::Options options = internal::QuietSolverOptions();
  options.max_num_iterations = iterations;
  options.linear_solver_type = ceres::DENSE_QR;  // Seven unknowns.
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return summary.final_cost;
}

}  // namespace

void Sim3RefinementOptions::Check() const {
  if (first_iterations < 1) internal::Fail(kWhere, "first_iterations must be >= 1");
  if (second_iterations < 0) internal::Fail(kWhere, "second_iterations must be >= 0");
  if (!(chi2_threshold > 0)) internal::Fail(kWhere, "chi2_threshold must be > 0");
}

Sim3RefinementResult RefineSim3(const std::vector<Sim3Correspondence>& correspondences,
                                const PinholeIntrinsics& intrinsics1, const PinholeIntrinsics& intrinsics2,
                                const Sim3& initial, const Sim3RefinementOptions& options) {
  options.Check();
  if (!initial.matrix().allFinite() || !(initial.scale() > 0)) internal::Fail(kWhere, "initial Sim3 is invalid");
  for (size_t i = 0; i < correspondences.size(); ++i) {
    const Sim3Correspondence& c = correspondences[i];
    if (!c.p1.allFinite() || !c.p2.allFinite() || !c.pixel1.allFinite() || !c.pixel2.allFinite() ||
        !(c.information1 > 0) || !(c.information2 > 0)) {
      internal::Fail(kWhere, "correspondence ", i, " is not finite or has information <= 0");
    }
  }
  Sim3Block block = ToSim3Block(initial);
  Sim3RefinementResult result;

  // In front of both cameras at the start: the residual is defined there.
  const Sim3 S_2_1 = initial.inverse();
  std::vector<bool> active(correspondences.size());
  for (size_t i = 0; i < correspondences.size(); ++i) {
    active[i] = (initial * correspondences[i].p2).z() > 0 && (S_2_1 * correspondences[i].p1).z() > 0;
  }
  for (int stage = 0; stage < 2; ++stage) {
    const int iterations = stage == 0 ? options.first_iterations : options.second_iterations;
    if (iterations == 0) break;
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    const std::unique_ptr<ceres::Manifold> manifold = MakeSim3Manifold();
    problem.AddParameterBlock(block.data(), kSim3BlockSize, manifold.get());
    int residuals = 0;
    for (size_t i = 0; i < correspondences.size(); ++i) {
      if (!active[i]) continue;
      auto* cost = new ceres::AutoDiffCostFunction<Sim3ReprojectionCost, 4, kSim3BlockSize>(
          new Sim3ReprojectionCost{correspondences[i], intrinsics1, intrinsics2});
      problem.AddResidualBlock(cost, new ceres::HuberLoss(std::sqrt(options.chi2_threshold)), block.data());
      ++residuals;
    }
    if (residuals < 3) break;  // Seven unknowns need at least three correspondences.
    if (stage == 0) {
      double cost = 0.0;
      problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
      result.initial_cost = cost;
    }
    result.final_cost = Solve(problem, iterations);
    active = Sim3Inliers(FromSim3Block(block), correspondences, intrinsics1, intrinsics2, options.chi2_threshold);
  }
  result.S_1_2 = FromSim3Block(block);
  result.inliers = Sim3Inliers(result.S_1_2, correspondences, intrinsics1, intrinsics2, options.chi2_threshold);
  for (const bool inlier : result.inliers) result.num_inliers += inlier ? 1 : 0;
  return result;
}

}  // namespace fwslam
