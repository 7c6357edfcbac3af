// Bundle adjustment: local BA with a fixed gauge, outliers, full BA of a
// two-view map, solver agreement, determinism, abort flag and input checks.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <future>
#include <random>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "fwslam/core/error.h"
#include "fwslam/core/timer.h"
#include "fwslam/optimization/bundle_adjustment.h"
#include "fwslam/optimization/synthetic_scene.h"

#include "../testing/error_message.h"

namespace fwslam {
namespace {

constexpr double kPixelNoise = 0.5;

SyntheticScene LocalScene(int num_keyframes, int num_points, double outliers, std::uint64_t seed) {
  SyntheticSceneOptions options;
  options.num_keyframes = num_keyframes;
  options.num_points = num_points;
  options.pixel_noise = kPixelNoise;
  options.outlier_fraction = outliers;
  options.seed = seed;
  return MakeSyntheticScene(options);
}

// Fixes the first `num_fixed` keyframes, perturbs the others' poses and every point.
BundleAdjustmentProblem Perturbed(const SyntheticScene& scene, int num_fixed, double rot_deg, double trans,
                                  double point_sigma, std::uint64_t seed) {
  BundleAdjustmentProblem problem = MakeBundleAdjustmentProblem(scene);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, point_sigma);
  for (size_t k = 0; k < problem.keyframes.size(); ++k) {
    problem.keyframes[k].fixed = static_cast<int>(k) < num_fixed;
    if (!problem.keyframes[k].fixed) {
      problem.keyframes[k].T_c_w = PerturbPose(problem.keyframes[k].T_c_w, rot_deg * kDegToRad, trans, &rng);
    }
  }
  for (BAPoint& point : problem.points) {
    const double dx = noise(rng), dy = noise(rng), dz = noise(rng);
    point.p_w += Vec3(dx, dy, dz);
  }
  return problem;
}

double CentreError(const SE3& a, const SE3& b) {
  return (a.inverse().translation() - b.inverse().translation()).norm();
}

// RMS of the 2-D pixel error at the optimum: sum |e|^2 ~ sigma^2 chi2(2N - dof),
// so the RMS is sigma sqrt((2N - dof) / N) with a relative spread of
// 1 / sqrt(2 (2N - dof)); the tests allow three times that spread.
struct ExpectedRms {
  double rms = 0.0;
  double tolerance = 0.0;
};
ExpectedRms ExpectedOptimumRms(int num_obs, int num_free_keyframes, int num_free_points) {
  const double redundancy = 2.0 * num_obs - (6.0 * num_free_keyframes + 3.0 * num_free_points);
  const double rms = kPixelNoise * std::sqrt(redundancy / num_obs);
  return {rms, 3.0 * rms / std::sqrt(2.0 * redundancy)};
}

// The optimum the solver reaches when started at the ground truth.
BundleAdjustmentResult OptimumFromTruth(const SyntheticScene& scene, const BundleAdjustmentProblem& problem,
                                        const BundleAdjustmentOptions& options) {
  BundleAdjustmentProblem truth = problem;
  for (size_t k = 0; k < truth.keyframes.size(); ++k) truth.keyframes[k].T_c_w = scene.T_c_w[k];
  for (size_t p = 0; p < truth.points.size(); ++p) truth.points[p].p_w = scene.p_w[p];
  return BundleAdjustment(truth, options);
}

TEST(BundleAdjustment, LocalBARecoversPerturbedPosesAndStructure) {
  const SyntheticScene scene = LocalScene(8, 600, 0.0, 41);
  const BundleAdjustmentProblem problem = Perturbed(scene, 2, 1.0, 0.1, 0.1, 3);
  BundleAdjustmentOptions options;
  options.max_iterations = 20;
  const BundleAdjustmentResult result = BundleAdjustment(problem, options);

  const BundleAdjustmentResult optimum = OptimumFromTruth(scene, problem, options);

  const int num_obs = static_cast<int>(problem.observations.size());
  const ExpectedRms expected = ExpectedOptimumRms(num_obs, result.summary.num_free_keyframes,
                                                  result.summary.num_free_points);
  double worst_rot = 0, worst_centre = 0, worst_rot_vs_optimum = 0, worst_centre_vs_optimum = 0;
  for (size_t k = 2; k < scene.T_c_w.size(); ++k) {
    worst_rot = std::max(worst_rot, RotationErrorDeg(result.T_c_w[k].rotation(), scene.T_c_w[k].rotation()));
    worst_centre = std::max(worst_centre, CentreError(result.T_c_w[k], scene.T_c_w[k]));
    worst_rot_vs_optimum = std::max(
        worst_rot_vs_optimum, RotationErrorDeg(result.T_c_w[k].rotation(), optimum.T_c_w[k].rotation()));
    worst_centre_vs_optimum = std::max(worst_centre_vs_optimum, CentreError(result.T_c_w[k], optimum.T_c_w[k]));
  }
  std::vector<double> point_errors, point_vs_optimum;
  for (size_t p = 0; p < scene.p_w.size(); ++p) {
    point_errors.push_back((result.p_w[p] - scene.p_w[p]).norm());
    point_vs_optimum.push_back((result.p_w[p] - optimum.p_w[p]).norm());
  }
  const double median_point = Median(point_errors);
  std::printf("%d obs, %s, %d iterations, rms %.3f px (expected %.3f +- %.3f), worst rot %.4f deg, worst centre"
              " %.2f mm, median point %.2f mm; vs optimum: %.5f deg, %.3f mm, median point %.3f mm; %.1f ms\n",
              num_obs, result.summary.linear_solver.c_str(), result.summary.iterations, result.rms_pixel_error,
              expected.rms, expected.tolerance, worst_rot, worst_centre * 1e3, median_point * 1e3,
              worst_rot_vs_optimum, worst_centre_vs_optimum * 1e3, Median(point_vs_optimum) * 1e3,
              result.summary.solve_ms);
  EXPECT_NEAR(result.rms_pixel_error, expected.rms, expected.tolerance);
  // The noise floor of this geometry (f = 500 px, 3.5 m of baseline, points
  // 5-15 m away) is ~3 cm in depth; the estimate must sit on the optimum.
  EXPECT_LT(worst_rot, 0.05);
  EXPECT_LT(worst_centre, 0.015);
  EXPECT_LT(median_point, 0.04);
  EXPECT_LT(worst_rot_vs_optimum, 1e-3);
  EXPECT_LT(worst_centre_vs_optimum, 1e-4);
  EXPECT_LT(Median(point_vs_optimum), 1e-3);
  // With 0.5 px noise and a 1 px-sigma threshold, no true observation is an outlier.
  EXPECT_EQ(result.outlier_indices.size(), 0u);
  // The gauge keyframes are returned untouched, bit for bit.
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(std::memcmp(result.T_c_w[k].matrix().data(), problem.keyframes[k].T_c_w.matrix().data(),
                          sizeof(double) * 16),
              0);
  }
}

TEST(BundleAdjustment, ReportsInjectedOutliers) {
  const SyntheticScene scene = LocalScene(6, 500, 0.05, 43);
  const BundleAdjustmentProblem problem = Perturbed(scene, 2, 0.5, 0.05, 0.05, 4);
  const BundleAdjustmentResult result = BundleAdjustment(problem);
  int injected = 0, detected = 0, false_positives = 0, true_obs = 0;
  for (size_t i = 0; i < scene.observations.size(); ++i) {
    const bool outlier = scene.observations[i].outlier;
    injected += outlier;
    true_obs += !outlier;
    detected += outlier && result.outliers[i];
    false_positives += !outlier && result.outliers[i];
  }
  std::printf("%d injected, %d detected, %d false positives of %d, rms %.3f px, %d iterations\n", injected, detected,
              false_positives, true_obs, result.rms_pixel_error, result.summary.iterations);
  EXPECT_GT(injected, 50);
  EXPECT_EQ(detected, injected);
  EXPECT_LT(false_positives, 0.02 * true_obs);
  EXPECT_EQ(result.outlier_indices.size(), static_cast<size_t>(detected + false_positives));
  EXPECT_TRUE(std::is_sorted(result.outlier_indices.begin(), result.outlier_indices.end()));
  EXPECT_LT(result.rms_pixel_error, kPixelNoise * std::sqrt(2.0));
}

// 0.5 % outliers: below refine_min_outlier_fraction the refine stage is
// skipped (exactly the first stage's iterations, as with refine_iterations =
// 0), above it runs; the skipped refine moves the keyframe centres by a small
// part of their error against the truth (the 15 mm bound of
// LocalBARecoversPerturbedPosesAndStructure), and the outliers are reported.
TEST(BundleAdjustment, RefineStageRunsOnlyAboveTheOutlierFraction) {
  const SyntheticScene scene = LocalScene(6, 500, 0.005, 43);
  const BundleAdjustmentProblem problem = Perturbed(scene, 2, 0.5, 0.05, 0.05, 4);
  BundleAdjustmentOptions converged;  // The first stage runs to convergence.
  converged.max_iterations = 20;
  BundleAdjustmentOptions first_only = converged;
  first_only.refine_iterations = 0;
  BundleAdjustmentOptions skipped = converged;
  skipped.refine_min_outlier_fraction = 0.01;
  BundleAdjustmentOptions refined = converged;
  refined.refine_min_outlier_fraction = 0.001;
  const BundleAdjustmentResult a = BundleAdjustment(problem, first_only);
  const BundleAdjustmentResult b = BundleAdjustment(problem, skipped);
  const BundleAdjustmentResult c = BundleAdjustment(problem, refined);
  double worst_centre = 0, worst_skipped = 0, worst_refined = 0;
  for (size_t k = 0; k < problem.keyframes.size(); ++k) {
    worst_centre = std::max(worst_centre, CentreError(b.T_c_w[k], c.T_c_w[k]));
    worst_skipped = std::max(worst_skipped, CentreError(b.T_c_w[k], scene.T_c_w[k]));
    worst_refined = std::max(worst_refined, CentreError(c.T_c_w[k], scene.T_c_w[k]));
  }
  std::printf("iterations: first stage %d, skipped refine %d, refined %d; outliers %zu / %zu; worst centre: "
              "skipped vs refined %.2f mm, vs truth %.2f / %.2f mm\n",
              a.summary.iterations, b.summary.iterations, c.summary.iterations, b.outlier_indices.size(),
              c.outlier_indices.size(), worst_centre * 1e3, worst_skipped * 1e3, worst_refined * 1e3);
  EXPECT_EQ(b.summary.iterations, a.summary.iterations);
  EXPECT_GT(c.summary.iterations, a.summary.iterations);
  EXPECT_EQ(b.outliers, a.outliers);
  EXPECT_GT(b.outlier_indices.size(), 5u);
  EXPECT_LT(worst_centre, 0.0025);
  EXPECT_LT(worst_skipped, 0.015);
}

// The initial map of monocular SLAM: two keyframes 1 m apart, the first fixed.
// The scale stays free (the caller sets it by median depth), so the check is
// up to scale.
TEST(BundleAdjustment, FullBAOfTwoViewMap) {
  SyntheticSceneOptions scene_options;
  scene_options.num_keyframes = 2;
  scene_options.num_points = 300;
  scene_options.keyframe_spacing = 1.0;
  scene_options.pixel_noise = kPixelNoise;
  scene_options.seed = 45;
  const SyntheticScene scene = MakeSyntheticScene(scene_options);
  const BundleAdjustmentProblem problem = Perturbed(scene, 1, 1.0, 0.05, 0.1, 5);
  BundleAdjustmentOptions options;
  options.max_iterations = 20;
  const BundleAdjustmentResult result = BundleAdjustment(problem, options);

  const Vec3 c0 = scene.T_c_w[0].inverse().translation();
  const Vec3 c1_true = scene.T_c_w[1].inverse().translation();
  const Vec3 c1 = result.T_c_w[1].inverse().translation();
  const double scale = (c1_true - c0).norm() / (c1 - c0).norm();
  const double direction_deg = std::acos(std::clamp((c1 - c0).normalized().dot((c1_true - c0).normalized()), -1.0, 1.0)) / kDegToRad;
  std::vector<double> point_errors;
  for (size_t p = 0; p < scene.p_w.size(); ++p) {
    point_errors.push_back((c0 + scale * (result.p_w[p] - c0) - scene.p_w[p]).norm());
  }
  const double rot = RotationErrorDeg(result.T_c_w[1].rotation(), scene.T_c_w[1].rotation());
  // One gauge direction (the scale) is free: 906 - 1 parameters are determined.
  const ExpectedRms expected = ExpectedOptimumRms(static_cast<int>(problem.observations.size()), 1, 300);
  const BundleAdjustmentResult optimum = OptimumFromTruth(scene, problem, options);
  std::printf("rms %.4f px (expected %.3f +- %.3f, from the truth %.4f), rot %.4f deg, baseline direction %.3f deg,"
              " scale %.4f, median point %.1f mm\n",
              result.rms_pixel_error, expected.rms, expected.tolerance, optimum.rms_pixel_error, rot, direction_deg,
              scale, Median(point_errors) * 1e3);
  EXPECT_NEAR(result.rms_pixel_error, expected.rms, expected.tolerance);
  EXPECT_NEAR(result.rms_pixel_error, optimum.rms_pixel_error, 1e-3);
  EXPECT_LT(rot, 0.05);
  EXPECT_LT(direction_deg, 0.5);
  EXPECT_NEAR(scale, 1.0, 0.05);  // Nothing pulls the free scale far from the start.
  // Depth noise floor with a 1 m baseline at 10 m and f = 500 px: ~10 cm.
  EXPECT_LT(Median(point_errors), 0.15);
  EXPECT_EQ(std::memcmp(result.T_c_w[0].matrix().data(), problem.keyframes[0].T_c_w.matrix().data(),
                        sizeof(double) * 16),
            0);
}

TEST(BundleAdjustment, DenseAndSparseSchurAgree) {
  const SyntheticScene scene = LocalScene(6, 300, 0.0, 47);
  const BundleAdjustmentProblem problem = Perturbed(scene, 2, 0.5, 0.05, 0.05, 6);
  BundleAdjustmentOptions options;
  options.linear_solver = BALinearSolver::kDenseSchur;
  const BundleAdjustmentResult dense = BundleAdjustment(problem, options);
  options.linear_solver = BALinearSolver::kSparseSchur;
  const BundleAdjustmentResult sparse = BundleAdjustment(problem, options);
  EXPECT_EQ(dense.summary.linear_solver, "DENSE_SCHUR");
  EXPECT_EQ(sparse.summary.linear_solver, "SPARSE_SCHUR (SUITE_SPARSE)");
  for (size_t k = 0; k < scene.T_c_w.size(); ++k) {
    EXPECT_LT((dense.T_c_w[k].matrix() - sparse.T_c_w[k].matrix()).norm(), 1e-8);
  }
  for (size_t p = 0; p < scene.p_w.size(); ++p) EXPECT_LT((dense.p_w[p] - sparse.p_w[p]).norm(), 1e-7);
  // kAuto picks the dense reduced system for a local window this small.
  options.linear_solver = BALinearSolver::kAuto;
  EXPECT_EQ(BundleAdjustment(problem, options).summary.linear_solver, "DENSE_SCHUR");
  options.dense_schur_max_free_keyframes = 2;
  EXPECT_EQ(BundleAdjustment(problem, options).summary.linear_solver, "SPARSE_SCHUR (SUITE_SPARSE)");
}

TEST(BundleAdjustment, BitIdenticalRunToRunWithOneThread) {
  const SyntheticScene scene = LocalScene(6, 400, 0.05, 49);
  const BundleAdjustmentProblem problem = Perturbed(scene, 2, 0.5, 0.05, 0.05, 7);
  for (BALinearSolver solver : {BALinearSolver::kDenseSchur, BALinearSolver::kSparseSchur}) {
    BundleAdjustmentOptions options;
    options.linear_solver = solver;
    const BundleAdjustmentResult a = BundleAdjustment(problem, options);
    const BundleAdjustmentResult b = BundleAdjustment(problem, options);
    for (size_t k = 0; k < a.T_c_w.size(); ++k) {
      EXPECT_EQ(std::memcmp(a.T_c_w[k].matrix().data(), b.T_c_w[k].matrix().data(), sizeof(double) * 16), 0);
    }
    for (size_t p = 0; p < a.p_w.size(); ++p) {
      EXPECT_EQ(std::memcmp(a.p_w[p].data(), b.p_w[p].data(), sizeof(double) * 3), 0);
    }
    EXPECT_EQ(a.outliers, b.outliers);
    EXPECT_EQ(a.summary.final_cost, b.summary.final_cost);
  }
}

TEST(BundleAdjustment, AbortFlagSetBeforehandStopsAtOnceAndKeepsInput) {
  const SyntheticScene scene = LocalScene(6, 300, 0.0, 51);
  const BundleAdjustmentProblem problem = Perturbed(scene, 2, 0.5, 0.05, 0.05, 8);
  std::atomic<bool> abort{true};
  BundleAdjustmentOptions options;
  options.abort = &abort;
  const BundleAdjustmentResult result = BundleAdjustment(problem, options);
  EXPECT_TRUE(result.summary.aborted);
  EXPECT_EQ(result.summary.iterations, 0);
  for (size_t k = 0; k < scene.T_c_w.size(); ++k) {
    EXPECT_LT((result.T_c_w[k].matrix() - problem.keyframes[k].T_c_w.matrix()).norm(), 1e-12);
  }
  for (size_t p = 0; p < scene.p_w.size(); ++p) EXPECT_EQ(result.p_w[p], problem.points[p].p_w);
}

// LocalMapping raises the flag from another thread when a keyframe arrives.
// The flag is raised a third of the way into the time a full solve takes. On a
// loaded machine the solver thread may not have finished one iteration by then
// (or may finish before the flag): the delay is then doubled (or halved) and
// the run repeated, a few times at most, until the stop lands mid-solve.
TEST(BundleAdjustment, AbortFlagFromAnotherThreadStopsARunningSolve) {
  const SyntheticScene scene = LocalScene(10, 1500, 0.0, 53);
  const BundleAdjustmentProblem problem = Perturbed(scene, 2, 0.5, 0.05, 0.05, 9);
  BundleAdjustmentOptions options;
  options.max_iterations = 1000;  // Zero tolerances: it runs until the cost stops changing at all.
  options.function_tolerance = 0.0;
  options.gradient_tolerance = 0.0;
  options.parameter_tolerance = 0.0;
  const BundleAdjustmentResult full = BundleAdjustment(problem, options);
  ASSERT_FALSE(full.summary.aborted);
  ASSERT_GE(full.summary.iterations, 10);

  constexpr int kMaxAttempts = 6;
  double delay_us = full.summary.solve_ms * 1e3 / 3;
  BundleAdjustmentResult result;
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    std::atomic<bool> abort{false};
    options.abort = &abort;
    auto future = std::async(std::launch::async, [&] { return BundleAdjustment(problem, options); });
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int64_t>(delay_us)));
    abort = true;
    result = future.get();
    std::printf("full solve: %d iterations in %.0f ms; flag after %.0f ms: aborted %d after %d iterations\n",
                full.summary.iterations, full.summary.solve_ms, delay_us / 1e3, result.summary.aborted,
                result.summary.iterations);
    if (result.summary.aborted && result.summary.iterations > 0) break;
    delay_us = result.summary.aborted ? 2 * delay_us : delay_us / 2;
  }
  EXPECT_TRUE(result.summary.aborted);
  EXPECT_GT(result.summary.iterations, 0);
  EXPECT_LT(result.summary.iterations, full.summary.iterations);
  // The progress made before the stop is kept.
  EXPECT_LT(result.rms_pixel_error, 1.0);
}

TEST(BundleAdjustment, FixedAndUnobservedBlocksAreReturnedUnchanged) {
  const SyntheticScene scene = LocalScene(5, 200, 0.0, 55);
  BundleAdjustmentProblem problem = Perturbed(scene, 2, 0.5, 0.05, 0.05, 10);
  for (int p = 0; p < 50; ++p) problem.points[p].fixed = true;
  problem.keyframes.push_back({MakeSE3(Quat::Identity(), Vec3(1, 2, 3)), false});  // Sees nothing.
  problem.points.push_back({Vec3(4, 5, 6), false});                                 // Seen by nobody.
  const BundleAdjustmentResult result = BundleAdjustment(problem);
  for (int p = 0; p < 50; ++p) EXPECT_EQ(result.p_w[p], problem.points[p].p_w);
  EXPECT_EQ(result.p_w.back(), Vec3(4, 5, 6));
  EXPECT_TRUE(result.T_c_w.back().isApprox(problem.keyframes.back().T_c_w, 0.0));
  EXPECT_EQ(result.summary.num_free_keyframes, 3);
  EXPECT_EQ(result.summary.num_free_points, 150);
}

std::string ErrorOf(const BundleAdjustmentProblem& problem, const BundleAdjustmentOptions& options = {}) {
  return test::ErrorMessage([&] { BundleAdjustment(problem, options); });
}

TEST(BundleAdjustment, RejectsBadInputWithOneLineErrors) {
  const SyntheticScene scene = LocalScene(3, 50, 0.0, 57);
  BundleAdjustmentProblem good = MakeBundleAdjustmentProblem(scene);
  good.keyframes[0].fixed = true;
  ASSERT_EQ(ErrorOf(good), "no error");

  BundleAdjustmentProblem bad_keyframe = good;
  bad_keyframe.observations[4].keyframe = 3;
  EXPECT_EQ(ErrorOf(bad_keyframe),
            "BundleAdjustmentProblem: observation 4 has keyframe index 3 out of range [0, 3)");
  BundleAdjustmentProblem bad_point = good;
  bad_point.observations[9].point = -1;
  EXPECT_EQ(ErrorOf(bad_point), "BundleAdjustmentProblem: observation 9 has point index -1 out of range [0, 50)");

  BundleAdjustmentProblem behind = good;
  const BAObservation& obs = behind.observations[2];
  behind.points[obs.point].p_w = behind.keyframes[obs.keyframe].T_c_w.inverse() * Vec3(0, 0, -2.5);
  EXPECT_EQ(ErrorOf(behind), "BundleAdjustmentProblem: observation 2 has depth -2.5 (must be > 0) in keyframe " +
                                 std::to_string(obs.keyframe));

  BundleAdjustmentProblem bad_information = good;
  bad_information.observations[1].information = -1.0;
  EXPECT_EQ(ErrorOf(bad_information), "BundleAdjustmentProblem: observation 1 has information -1 (must be > 0)");

  BundleAdjustmentProblem no_gauge = good;
  no_gauge.keyframes[0].fixed = false;
  EXPECT_EQ(ErrorOf(no_gauge), "BundleAdjustmentProblem: no observed keyframe is fixed (the caller must fix the gauge)");

  BundleAdjustmentOptions bad_options;
  bad_options.num_threads = 0;
  EXPECT_EQ(ErrorOf(good, bad_options), "BundleAdjustmentOptions: num_threads must be >= 1 (got 0)");
}

}  // namespace
}  // namespace fwslam

namespace fwslam {
namespace {

TEST(BundleAdjustment, EmptyProblemReturnsItsInput) {
  BundleAdjustmentProblem problem;
  problem.intrinsics = PinholeIntrinsics{500.0, 500.0, 319.5, 239.5};
  problem.keyframes.push_back({MakeSE3(Quat::Identity(), Vec3(1, 0, 0)), false});
  problem.points.push_back({Vec3(0, 0, 5), false});
  const BundleAdjustmentResult result = BundleAdjustment(problem);
  EXPECT_EQ(result.summary.iterations, 0);
  EXPECT_TRUE(result.outliers.empty());
  EXPECT_TRUE(result.T_c_w[0].isApprox(problem.keyframes[0].T_c_w, 0.0));
  EXPECT_EQ(result.p_w[0], Vec3(0, 0, 5));
}

// Points refined against fixed poses (e.g. after a loop correction).
TEST(BundleAdjustment, StructureOnlyRecoversPoints) {
  const SyntheticScene scene = LocalScene(6, 300, 0.0, 59);
  BundleAdjustmentProblem problem = Perturbed(scene, 6, 0.0, 0.0, 0.2, 11);
  const BundleAdjustmentResult result = BundleAdjustment(problem);
  const BundleAdjustmentResult optimum = OptimumFromTruth(scene, problem, {});
  EXPECT_EQ(result.summary.linear_solver, "SPARSE_NORMAL_CHOLESKY");
  EXPECT_EQ(result.summary.num_free_keyframes, 0);
  // Points seen by one keyframe only have no depth constraint; skip them.
  std::vector<int> num_views(scene.p_w.size(), 0);
  for (const BAObservation& obs : problem.observations) ++num_views[obs.point];
  std::vector<double> vs_optimum;
  for (size_t p = 0; p < scene.p_w.size(); ++p) {
    if (num_views[p] >= 2) vs_optimum.push_back((result.p_w[p] - optimum.p_w[p]).norm());
  }
  ASSERT_GT(vs_optimum.size(), 250u);
  // The solver stops on the relative cost change, before the flattest points
  // (two close views, 15 m away) have settled to the last millimetre.
  std::printf("vs optimum: median %.4f mm, worst %.2f mm; cost %.3f vs %.3f\n", Median(vs_optimum) * 1e3,
              *std::max_element(vs_optimum.begin(), vs_optimum.end()) * 1e3, result.summary.final_cost,
              optimum.summary.final_cost);
  EXPECT_LT(Median(vs_optimum), 1e-4);
  EXPECT_LT(*std::max_element(vs_optimum.begin(), vs_optimum.end()), 0.01);
  EXPECT_NEAR(result.summary.final_cost, optimum.summary.final_cost, 1e-4 * optimum.summary.final_cost);
}

// Two threads parallelise Jacobians and the Schur elimination; the solution
// matches the single-threaded one to rounding.
TEST(BundleAdjustment, TwoThreadsMatchOneThread) {
  const SyntheticScene scene = LocalScene(6, 400, 0.05, 61);
  const BundleAdjustmentProblem problem = Perturbed(scene, 2, 0.5, 0.05, 0.05, 12);
  BundleAdjustmentOptions options;
  const BundleAdjustmentResult one = BundleAdjustment(problem, options);
  options.num_threads = 2;
  const BundleAdjustmentResult two = BundleAdjustment(problem, options);
  EXPECT_EQ(one.outliers, two.outliers);
  for (size_t k = 0; k < scene.T_c_w.size(); ++k) {
    EXPECT_LT((one.T_c_w[k].matrix() - two.T_c_w[k].matrix()).norm(), 1e-8);
  }
  for (size_t p = 0; p < scene.p_w.size(); ++p) EXPECT_LT((one.p_w[p] - two.p_w[p]).norm(), 1e-7);
}

}  // namespace
}  // namespace fwslam
