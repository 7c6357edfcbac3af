// Analytic Jacobians of the cost functions against numeric differentiation
// (ceres::GradientChecker, through the pose manifold), and the rotation prior.

#include <memory>
#include <random>
#include <vector>

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include "fwslam/optimization/pose_parameterization.h"
#include "fwslam/optimization/reprojection_error.h"
#include "fwslam/optimization/synthetic_scene.h"

namespace fwslam {
namespace {

const PinholeIntrinsics kIntrinsics{520.0, 510.0, 320.5, 240.5};
constexpr double kMinDepth = 1e-6;

// Relative precision of the analytic vs numeric Jacobians.
constexpr double kJacobianPrecision = 1e-7;

// GradientChecker differentiates with Ridders' method; its default initial
// step (1 % of the parameter) extrapolates to a wrong value on some quaternion
// coordinates (checked against plain central differences at 1e-4..1e-8), so
// start at 0.1 %.
ceres::NumericDiffOptions CheckerOptions() {
  ceres::NumericDiffOptions options;
  options.ridders_relative_initial_step_size = 1e-3;
  return options;
}

SE3 RandomPose(std::mt19937_64* rng) {
  return PerturbPose(SE3::Identity(), 0.6, 0.5, rng);
}

TEST(ReprojectionError, JacobiansMatchNumericDifferentiation) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lateral(-2.0, 2.0);
  std::uniform_real_distribution<double> depth(2.0, 12.0);
  const std::unique_ptr<ceres::Manifold> manifold = MakePoseManifold();
  const std::vector<const ceres::Manifold*> manifolds{manifold.get(), nullptr};
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T_c_w = RandomPose(&rng);
    const Vec3 p_c(lateral(rng), lateral(rng), depth(rng));
    const Vec3 p_w = T_c_w.inverse() * p_c;
    const Vec2 pixel = kIntrinsics.Project(p_c) + Vec2(1.5, -0.7);
    const ReprojectionError cost(kIntrinsics, pixel, 0.7, kMinDepth);
    PoseBlock pose = ToPoseBlock(T_c_w);
    const double* parameters[] = {pose.data(), p_w.data()};
    ceres::GradientChecker checker(&cost, &manifolds, CheckerOptions());
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters, kJacobianPrecision, &results))
        << "trial " << trial << ": " << results.error_log;
    // The residual is the whitened pixel error.
    EXPECT_NEAR(results.residuals[0], std::sqrt(0.7) * -1.5, 1e-9);
    EXPECT_NEAR(results.residuals[1], std::sqrt(0.7) * 0.7, 1e-9);
  }
}

TEST(PoseOnlyReprojectionError, JacobianMatchesNumericDifferentiation) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> lateral(-3.0, 3.0);
  std::uniform_real_distribution<double> depth(1.0, 20.0);
  const std::unique_ptr<ceres::Manifold> manifold = MakePoseManifold();
  const std::vector<const ceres::Manifold*> manifolds{manifold.get()};
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T_c_w = RandomPose(&rng);
    const Vec3 p_c(lateral(rng), lateral(rng), depth(rng));
    const Vec3 p_w = T_c_w.inverse() * p_c;
    const PoseOnlyReprojectionError cost(kIntrinsics, kIntrinsics.Project(p_c) + Vec2(-2.0, 0.3), 1.44,
                                         p_w, kMinDepth);
    PoseBlock pose = ToPoseBlock(T_c_w);
    const double* parameters[] = {pose.data()};
    ceres::GradientChecker checker(&cost, &manifolds, CheckerOptions());
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters, kJacobianPrecision, &results))
        << "trial " << trial << ": " << results.error_log;
  }
}

TEST(ReprojectionError, PointBehindCameraIsInfeasible) {
  const ReprojectionError cost(kIntrinsics, Vec2(100, 100), 1.0, 0.1);
  const PoseBlock pose = ToPoseBlock(SE3::Identity());
  const Vec3 behind(0.2, 0.1, -3.0);
  const Vec3 too_close(0.2, 0.1, 0.05);
  double residuals[2];
  const double* parameters_behind[] = {pose.data(), behind.data()};
  const double* parameters_close[] = {pose.data(), too_close.data()};
  EXPECT_FALSE(cost.Evaluate(parameters_behind, residuals, nullptr));
  EXPECT_FALSE(cost.Evaluate(parameters_close, residuals, nullptr));
}

TEST(RotationPriorCost, ResidualIsScaledRotationErrorAndJacobianChecks) {
  const Mat3 R_prior = ExpSO3(Vec3(0.1, -0.2, 0.3));
  const double information = 400.0;  // sigma = 0.05 rad.
  const std::unique_ptr<ceres::CostFunction> cost = MakeRotationPriorCost(R_prior, information);
  const Vec3 error(0.01, 0.02, -0.015);
  SE3 T_c_w = SE3::Identity();
  T_c_w.linear() = ExpSO3(error) * R_prior;
  T_c_w.translation() = Vec3(1, 2, 3);
  PoseBlock pose = ToPoseBlock(T_c_w);
  const double* parameters[] = {pose.data()};
  double residuals[3];
  ASSERT_TRUE(cost->Evaluate(parameters, residuals, nullptr));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(residuals[i], 20.0 * error[i], 1e-12);

  const std::unique_ptr<ceres::Manifold> manifold = MakePoseManifold();
  const std::vector<const ceres::Manifold*> manifolds{manifold.get()};
  ceres::GradientChecker checker(cost.get(), &manifolds, CheckerOptions());
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(parameters, kJacobianPrecision, &results)) << results.error_log;
}

TEST(PoseParameterization, RoundTripsAndMatchesRotationMatrix) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const SE3 T = RandomPose(&rng);
    const PoseBlock block = ToPoseBlock(T);
    EXPECT_LT((FromPoseBlock(block).matrix() - T.matrix()).norm(), 1e-14);
    EXPECT_LT((QuaternionPolynomialMatrix(block.data()) - T.rotation()).norm(), 1e-14);
  }
}

}  // namespace
}  // namespace fwslam
