// Motion-only pose optimization: accuracy, outlier rounds, rotation prior,
// determinism and input checks.

#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "fwslam/core/error.h"
#include "fwslam/optimization/pose_optimization.h"
#include "fwslam/optimization/synthetic_scene.h"

#include "../testing/error_message.h"

namespace fwslam {
namespace {


// One keyframe seeing points 5-15 m away with 0.5 px noise, in a 1920x1080
// camera (f = 1400 px, the SLAM's target resolution). The noise alone leaves a
// lateral position error (rotation/translation coupling) of 0.44 mm RMS at
// 1500 points here, 0.67 mm at 1280x720 (f = 900) and ~1.5 mm at 640x480 (f =
// 500, 1000 points): the bound of 1 mm is about the estimator's noise floor,
// so the test also checks convergence to the optimum reached from the truth.
SyntheticScene MotionScene(int num_points, double outlier_fraction, std::uint64_t seed) {
  SyntheticSceneOptions options;
  options.intrinsics = PinholeIntrinsics{1400.0, 1400.0, 959.5, 539.5};
  options.width = 1920;
  options.height = 1080;
  options.num_keyframes = 1;
  options.num_points = num_points;
  options.pixel_noise = 0.5;
  options.outlier_fraction = outlier_fraction;
  options.seed = seed;
  return MakeSyntheticScene(options);
}

double CentreError(const SE3& a, const SE3& b) {
  return (a.inverse().translation() - b.inverse().translation()).norm();
}

TEST(PoseOptimization, RecoversPerturbedPose) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    const SyntheticScene scene = MotionScene(1500, 0.0, 100 + trial);
    PoseOptimizationProblem problem = MakePoseOptimizationProblem(scene, 0);
    const PoseOptimizationResult optimum = PoseOptimization(problem);  // Started at the truth.
    problem.T_c_w = PerturbPose(problem.T_c_w, 2.0 * kDegToRad, 0.3, &rng);
    const PoseOptimizationResult result = PoseOptimization(problem);
    ASSERT_TRUE(result.success);
    const double rot_deg = RotationErrorDeg(result.T_c_w.rotation(), scene.T_c_w[0].rotation());
    const double centre_m = CentreError(result.T_c_w, scene.T_c_w[0]);
    std::printf("trial %d: %zu obs, rot %.4f deg, centre %.2f mm, rms %.3f px, inliers %d\n", trial,
                problem.observations.size(), rot_deg, centre_m * 1e3, result.rms_pixel_error,
                result.num_inliers);
    EXPECT_LT(rot_deg, 0.05);
    EXPECT_LT(centre_m, 1e-3);
    EXPECT_LT((result.T_c_w.translation() - scene.T_c_w[0].translation()).norm(), 1e-3);
    // Converged to the optimum within ~1 % of the noise floor (the solver
    // stops on Ceres' relative function tolerance of 1e-6).
    EXPECT_LT(RotationErrorDeg(result.T_c_w.rotation(), optimum.T_c_w.rotation()), 1e-4);
    EXPECT_LT(CentreError(result.T_c_w, optimum.T_c_w), 1e-5);
    EXPECT_EQ(result.num_inliers, static_cast<int>(problem.observations.size()));
    EXPECT_LE(result.rounds, 2);  // Nothing to reclassify: the scheme stops early.
    // 0.5 px per axis: the RMS of the 2-D error is close to 0.5 * sqrt(2).
    EXPECT_NEAR(result.rms_pixel_error, 0.5 * std::sqrt(2.0), 0.05);
  }
}

TEST(PoseOptimization, FlagsInjectedGrossOutliers) {
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 3; ++trial) {
    const SyntheticScene scene = MotionScene(1500, 0.2, 200 + trial);
    PoseOptimizationProblem problem = MakePoseOptimizationProblem(scene, 0);
    problem.T_c_w = PerturbPose(problem.T_c_w, 1.0 * kDegToRad, 0.1, &rng);
    const PoseOptimizationResult result = PoseOptimization(problem);
    ASSERT_TRUE(result.success);
    int injected = 0, detected = 0, false_positives = 0, true_matches = 0;
    for (size_t i = 0; i < scene.observations.size(); ++i) {
      const bool injected_outlier = scene.observations[i].outlier;
      injected += injected_outlier ? 1 : 0;
      true_matches += injected_outlier ? 0 : 1;
      detected += injected_outlier && !result.inliers[i] ? 1 : 0;
      false_positives += !injected_outlier && !result.inliers[i] ? 1 : 0;
    }
    const double rot_deg = RotationErrorDeg(result.T_c_w.rotation(), scene.T_c_w[0].rotation());
    const double centre_m = CentreError(result.T_c_w, scene.T_c_w[0]);
    std::printf("trial %d: %d injected, %d detected, %d false positives of %d, rot %.4f deg, centre %.2f mm\n",
                trial, injected, detected, false_positives, true_matches, rot_deg, centre_m * 1e3);
    EXPECT_GT(injected, 250);
    EXPECT_EQ(detected, injected);
    EXPECT_LT(false_positives, 0.02 * true_matches);
    EXPECT_EQ(result.num_inliers, static_cast<int>(scene.observations.size()) - detected - false_positives);
    EXPECT_LT(rot_deg, 0.05);
    EXPECT_LT(centre_m, 2e-3);
  }
}

// Eight points in a 40 px patch 9-11 m away: a small rotation about the image
// axes and a sideways translation move them almost alike, so the pose is
// poorly determined. The stabilizer's inter-frame rotation pins the rotation.
TEST(PoseOptimization, RotationPriorResolvesDegenerateGeometry) {
  const PinholeIntrinsics K{500.0, 500.0, 319.5, 239.5};
  const SE3 T_prev_w = MakeSE3(Quat(Eigen::AngleAxisd(0.3, Vec3(0, 1, 0))), Vec3(0.5, -0.2, 1.0));
  const SE3 T_cur_prev = MakeSE3(Quat(Eigen::AngleAxisd(0.02, Vec3(1, 0.5, 0).normalized())), Vec3(-0.05, 0, 0.1));
  const SE3 T_cur_w = T_cur_prev * T_prev_w;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> offset(-20.0, 20.0);
  std::uniform_real_distribution<double> depth(9.0, 11.0);
  std::normal_distribution<double> noise(0.0, 0.5);
  PoseOptimizationProblem problem;
  problem.intrinsics = K;
  for (int i = 0; i < 8; ++i) {
    const Vec2 px(K.cx + offset(rng), K.cy + offset(rng));
    const Vec3 p_c = depth(rng) * K.Unproject(px);
    const double nx = noise(rng);
    const double ny = noise(rng);
    problem.observations.push_back({px + Vec2(nx, ny), 1.0, T_cur_w.inverse() * p_c});
  }
  // The prediction is off by 1.5 deg about y and 10 cm.
  problem.T_c_w = MakeSE3(Quat(Eigen::AngleAxisd(1.5 * kDegToRad, Vec3(0, 1, 0))), Vec3(0.1, 0, 0)) * T_cur_w;
  PoseOptimizationOptions options;
  options.min_inliers = 3;

  const PoseOptimizationResult free_result = PoseOptimization(problem, options);
  const double free_rot = RotationErrorDeg(free_result.T_c_w.rotation(), T_cur_w.rotation());
  const double free_centre = CentreError(free_result.T_c_w, T_cur_w);

  constexpr double kPriorSigmaRad = 0.05 * kDegToRad;
  problem.rotation_prior =
      RotationPrior::FromInterFrame(T_cur_prev.rotation(), T_prev_w.rotation(), kPriorSigmaRad);
  EXPECT_LT(RotationErrorDeg(problem.rotation_prior.R_c_w, T_cur_w.rotation()), 1e-9);
  EXPECT_NEAR(problem.rotation_prior.information, 1.0 / (kPriorSigmaRad * kPriorSigmaRad), 1e-6);
  const PoseOptimizationResult prior_result = PoseOptimization(problem, options);
  const double prior_rot = RotationErrorDeg(prior_result.T_c_w.rotation(), T_cur_w.rotation());
  const double prior_centre = CentreError(prior_result.T_c_w, T_cur_w);
  std::printf("without prior: rot %.3f deg, centre %.1f mm; with prior: rot %.4f deg, centre %.1f mm\n",
              free_rot, free_centre * 1e3, prior_rot, prior_centre * 1e3);
  EXPECT_GT(free_rot, 0.3);  // The degeneracy is real.
  EXPECT_LT(prior_rot, 0.05);
  EXPECT_LT(prior_rot, 0.1 * free_rot);
  EXPECT_LT(prior_centre, 0.5 * free_centre);
  EXPECT_EQ(prior_result.num_inliers, 8);
}

TEST(PoseOptimization, BitIdenticalRunToRun) {
  const SyntheticScene scene = MotionScene(800, 0.2, 33);
  std::mt19937_64 rng(2);
  PoseOptimizationProblem problem = MakePoseOptimizationProblem(scene, 0);
  problem.T_c_w = PerturbPose(problem.T_c_w, 1.0 * kDegToRad, 0.1, &rng);
  const PoseOptimizationResult a = PoseOptimization(problem);
  const PoseOptimizationResult b = PoseOptimization(problem);
  EXPECT_EQ(std::memcmp(a.T_c_w.matrix().data(), b.T_c_w.matrix().data(), sizeof(double) * 16), 0);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.final_cost, b.final_cost);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(PoseOptimization, TooFewMatchesReportsFailureAndKeepsPose) {
  const SyntheticScene scene = MotionScene(1000, 0.0, 4);
  PoseOptimizationProblem problem = MakePoseOptimizationProblem(scene, 0);
  problem.observations.resize(5);
  const PoseOptimizationResult result = PoseOptimization(problem);  // min_inliers = 10.
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.rounds, 0);
  EXPECT_EQ(result.num_inliers, 5);
  EXPECT_TRUE(result.T_c_w.isApprox(problem.T_c_w, 1e-12));
}

std::string ErrorOf(const PoseOptimizationProblem& problem, const PoseOptimizationOptions& options = {}) {
  return test::ErrorMessage([&] { PoseOptimization(problem, options); });
}

TEST(PoseOptimization, RejectsBadInputWithOneLineErrors) {
  const SyntheticScene scene = MotionScene(50, 0.0, 8);
  const PoseOptimizationProblem good = MakePoseOptimizationProblem(scene, 0);

  PoseOptimizationProblem behind = good;
  behind.observations[3].p_w = good.T_c_w.inverse() * Vec3(0.5, 0.5, -10.0);
  EXPECT_EQ(ErrorOf(behind),
            "PoseOptimizationProblem: observation 3 has depth -10 (must be > 0) in the initial pose");

  PoseOptimizationProblem bad_information = good;
  bad_information.observations[7].information = 0.0;
  EXPECT_EQ(ErrorOf(bad_information), "PoseOptimizationProblem: observation 7 has information 0 (must be > 0)");

  PoseOptimizationProblem bad_camera = good;
  bad_camera.intrinsics.fx = -1.0;
  EXPECT_EQ(ErrorOf(bad_camera), "PoseOptimizationProblem: intrinsics need finite fx, fy > 0 (got fx=-1 fy=1400)");

  PoseOptimizationProblem bad_prior = good;
  bad_prior.rotation_prior.enabled = true;
  EXPECT_EQ(ErrorOf(bad_prior),
            "PoseOptimizationProblem: rotation prior needs a finite R_c_w and information > 0 (got 0)");

  PoseOptimizationOptions bad_options;
  bad_options.num_rounds = 0;
  EXPECT_EQ(ErrorOf(good, bad_options), "PoseOptimizationOptions: num_rounds must be >= 1 (got 0)");
  EXPECT_THROW(RotationPrior::FromInterFrame(Mat3::Identity(), Mat3::Identity(), 0.0), Error);
}

}  // namespace
}  // namespace fwslam

namespace fwslam {
namespace {

// With no matches at all, the rotation prior alone sets the rotation and the
// translation stays where it was.
TEST(PoseOptimization, PriorOnlyProblemTakesThePriorRotation) {
  PoseOptimizationProblem problem;
  problem.intrinsics = PinholeIntrinsics{500.0, 500.0, 319.5, 239.5};
  problem.T_c_w = MakeSE3(Quat::Identity(), Vec3(1, 2, 3));
  problem.rotation_prior.enabled = true;
  problem.rotation_prior.R_c_w = ExpSO3(Vec3(0.02, -0.01, 0.03));
  problem.rotation_prior.information = 1e4;
  PoseOptimizationOptions options;
  options.min_inliers = 0;
  const PoseOptimizationResult result = PoseOptimization(problem, options);
  EXPECT_TRUE(result.success);
  EXPECT_EQ(result.num_inliers, 0);
  EXPECT_LT(RotationErrorDeg(result.T_c_w.rotation(), problem.rotation_prior.R_c_w), 1e-6);
  EXPECT_LT((result.T_c_w.translation() - Vec3(1, 2, 3)).norm(), 1e-12);
}

}  // namespace
}  // namespace fwslam
