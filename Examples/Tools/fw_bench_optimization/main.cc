// fw_bench_optimization: time per solve of the optimization module's problems
// on synthetic scenes (fixed seeds), one thread and two.
//
//   fw_bench_optimization [--repeats N] [--quick]
//
// Motion-only: 300-1500 observations (10 % gross outliers, the prediction off
// by 1 deg / 10 cm). Local BA: 10 and 20 keyframes with 2000-5000 points, the
// oldest fifth of the keyframes fixed, poses off by 0.5 deg / 5 cm and points
// by 5 cm, 5 % outliers; DENSE_SCHUR and SPARSE_SCHUR (SuiteSparse).

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <random>
#include <string>
#include <vector>

#include "fwslam/core/error.h"
#include "fwslam/core/timer.h"
#include "fwslam/optimization/bundle_adjustment.h"
#include "fwslam/optimization/pose_optimization.h"
#include "fwslam/optimization/synthetic_scene.h"

namespace fwslam {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

struct BenchOptions {
  int repeats = 20;
  bool quick = false;
};

BenchOptions ParseArgs(int argc, char** argv) {
  BenchOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--repeats" && i + 1 < argc) {
      options.repeats = std::atoi(argv[++i]);
      if (options.repeats < 1) ThrowInputError("--repeats", "must be >= 1");
    } else if (arg == "--quick") {
      options.quick = true;
    } else {
      ThrowInputError(arg, "unknown argument (usage: fw_bench_optimization [--repeats N] [--quick])");
    }
  }
  return options;
}

// The 1280x720 camera of the rendered flights.
SyntheticSceneOptions SceneOptions(int num_keyframes, int num_points, double outliers, std::uint64_t seed) {
  SyntheticSceneOptions options;
  options.intrinsics = PinholeIntrinsics{900.0, 900.0, 639.5, 359.5};
  options.width = 1280;
  options.height = 720;
  options.num_keyframes = num_keyframes;
  options.num_points = num_points;
  options.num_levels = 8;
  options.outlier_fraction = outliers;
  options.seed = seed;
  return options;
}

void BenchMotionOnly(const BenchOptions& bench) {
  std::printf("Motion-only pose optimization (4 rounds x 10 iterations, 10 %% outliers)\n");
  std::printf("%8s %8s %10s %10s %8s %8s %10s\n", "obs", "threads", "median_ms", "mean_ms", "iters",
              "inliers", "rot_deg");
  for (int num_obs : {300, 700, 1500}) {
    const SyntheticScene scene = MakeSyntheticScene(SceneOptions(1, num_obs, 0.1, 7));
    std::mt19937_64 rng(3);
    PoseOptimizationProblem problem = MakePoseOptimizationProblem(scene, 0);
    problem.T_c_w = PerturbPose(problem.T_c_w, 1.0 * kDegToRad, 0.1, &rng);
    for (int threads : {1, 2}) {
      PoseOptimizationOptions options;
      options.num_threads = threads;
      std::vector<double> ms;
      PoseOptimizationResult result;
      for (int r = 0; r < bench.repeats; ++r) {
        const Timer timer;
        result = PoseOptimization(problem, options);
        ms.push_back(timer.ElapsedMs());
      }
      double mean = 0;
      for (double m : ms) mean += m / ms.size();
      std::printf("%8zu %8d %10.3f %10.3f %8d %8d %10.4f\n", problem.observations.size(), threads, Median(ms),
                  mean, result.iterations, result.num_inliers,
                  RotationErrorDeg(result.T_c_w.rotation(), scene.T_c_w[0].rotation()));
    }
  }
}

BundleAdjustmentProblem PerturbedLocalBA(const SyntheticScene& scene, std::uint64_t seed) {
  BundleAdjustmentProblem problem = MakeBundleAdjustmentProblem(scene);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  const int num_fixed = std::max<int>(2, scene.T_c_w.size() / 5);
  for (size_t k = 0; k < problem.keyframes.size(); ++k) {
    problem.keyframes[k].fixed = static_cast<int>(k) < num_fixed;
    if (!problem.keyframes[k].fixed) {
      problem.keyframes[k].T_c_w = PerturbPose(problem.keyframes[k].T_c_w, 0.5 * kDegToRad, 0.05, &rng);
    }
  }
  for (BAPoint& point : problem.points) {
    const double dx = noise(rng), dy = noise(rng), dz = noise(rng);
    point.p_w += Vec3(dx, dy, dz);
  }
  return problem;
}

void BenchBundleAdjustment(const BenchOptions& bench) {
  std::printf("\nLocal bundle adjustment (10 iterations + 5 refine iterations, 5 %% outliers)\n");
  std::printf("%4s %6s %7s %-28s %7s %10s %10s %6s %8s\n", "kfs", "points", "threads", "linear_solver",
              "obs", "median_ms", "mean_ms", "iters", "rms_px");
  const std::vector<std::pair<int, int>> sizes =
      bench.quick ? std::vector<std::pair<int, int>>{{10, 2000}}
                  : std::vector<std::pair<int, int>>{{10, 2000}, {10, 5000}, {20, 2000}, {20, 5000}};
  const int repeats = std::max(1, bench.repeats / 4);
  for (const auto& [num_keyframes, num_points] : sizes) {
    const SyntheticScene scene = MakeSyntheticScene(SceneOptions(num_keyframes, num_points, 0.05, 11));
    const BundleAdjustmentProblem problem = PerturbedLocalBA(scene, 5);
    for (BALinearSolver solver : {BALinearSolver::kDenseSchur, BALinearSolver::kSparseSchur}) {
      for (int threads : {1, 2}) {
        BundleAdjustmentOptions options;
        options.linear_solver = solver;
        options.num_threads = threads;
        std::vector<double> ms;
        BundleAdjustmentResult result;
        for (int r = 0; r < repeats; ++r) {
          result = BundleAdjustment(problem, options);
          ms.push_back(result.summary.solve_ms);
        }
        double mean = 0;
        for (double m : ms) mean += m / ms.size();
        std::printf("%4d %6d %7d %-28s %7zu %10.2f %10.2f %6d %8.3f\n", num_keyframes, num_points, threads,
                    result.summary.linear_solver.c_str(), problem.observations.size(), Median(ms), mean,
                    result.summary.iterations, result.rms_pixel_error);
      }
    }
  }
}

}  // namespace
}  // namespace fwslam

int main(int argc, char** argv) {
  try {
    const fwslam::BenchOptions options = fwslam::ParseArgs(argc, argv);
    fwslam::BenchMotionOnly(options);
    fwslam::BenchBundleAdjustment(options);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "fw_bench_optimization: %s\n", error.what());
    return 1;
  }
  return 0;
}
