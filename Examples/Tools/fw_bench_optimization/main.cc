// fw_bench_optimization: time per solve of the optimization module's problems
// on synthetic scenes (fixed seeds), one thread and two.
//
//   fw_bench_optimization [--repeats N] [--quick]
//
// Motion-only: 300-1500 observations (10 % gross outliers, the prediction off
// by 1 deg / 10 cm). Local BA: 10 and 20 keyframes with 2000-5000 points, the
// oldest fifth of the keyframes fixed, poses off by 0.5 deg / 5 cm and points
// by 5 cm, 5 % outliers; DENSE_SCHUR and SPARSE_SCHUR (SuiteSparse); keyframes
// 0.5 m apart (points seen by ~8-14 keyframes, the worst case) and 2 m apart.
// cpu_ms is process CPU time, the steadier figure on a shared machine.

#include <time.h>

#include <algorithm>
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


// Process CPU time, ms: on a loaded shared machine it is a steadier figure
// than wall time for single-threaded solves (it sums the threads otherwise).
double CpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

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
SyntheticSceneOptions SceneOptions(int num_keyframes, int num_points, double outliers, std::uint64_t seed,
                                   double keyframe_spacing = 0.5) {
  SyntheticSceneOptions options;
  options.keyframe_spacing = keyframe_spacing;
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
  const PoseOptimizationOptions defaults;
  std::printf("Motion-only pose optimization (up to %d rounds x %d iterations, 10 %% outliers)\n",
              defaults.num_rounds, defaults.iterations_per_round);
  std::printf("%8s %8s %10s %10s %10s %7s %6s %8s %10s\n", "obs", "threads", "median_ms", "min_ms", "cpu_ms",
              "rounds", "iters", "inliers", "rot_deg");
  for (int num_obs : {300, 700, 1500}) {
    const SyntheticScene scene = MakeSyntheticScene(SceneOptions(1, num_obs, 0.1, 7));
    std::mt19937_64 rng(3);
    PoseOptimizationProblem problem = MakePoseOptimizationProblem(scene, 0);
    problem.T_c_w = PerturbPose(problem.T_c_w, 1.0 * kDegToRad, 0.1, &rng);
    for (int threads : {1, 2}) {
      PoseOptimizationOptions options;
      options.num_threads = threads;
      std::vector<double> ms, cpu;
      PoseOptimizationResult result;
      for (int r = 0; r < bench.repeats; ++r) {
        const Timer timer;
        const double cpu_start = CpuMs();
        result = PoseOptimization(problem, options);
        cpu.push_back(CpuMs() - cpu_start);
        ms.push_back(timer.ElapsedMs());
      }
      std::printf("%8zu %8d %10.3f %10.3f %10.3f %7d %6d %8d %10.4f\n", problem.observations.size(), threads,
                  Median(ms), *std::min_element(ms.begin(), ms.end()), Median(cpu), result.rounds,
                  result.iterations, result.num_inliers,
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
  const BundleAdjustmentOptions defaults;
  std::printf("\nLocal bundle adjustment (%d iterations + %d refine iterations, 5 %% outliers)\n",
              defaults.max_iterations, defaults.refine_iterations);
  std::printf("(spacing: metres between keyframes; 0.5 m makes most points visible in every keyframe)\n");
  std::printf("%4s %6s %7s %7s %-28s %7s %10s %8s %8s %8s %8s %8s %6s %7s\n", "kfs", "points", "spacing",
              "threads", "linear_solver", "obs", "median_ms", "min_ms", "cpu_ms", "prep_ms", "eval_ms", "linsol",
              "iters", "rms_px");
  struct Size {
    int keyframes;
    int points;
    double spacing;
  };
  const std::vector<Size> sizes =
      bench.quick ? std::vector<Size>{{10, 2000, 0.5}}
                  : std::vector<Size>{{10, 2000, 0.5}, {10, 5000, 0.5}, {20, 2000, 0.5}, {20, 5000, 0.5},
                                      {20, 5000, 2.0}};
  const int repeats = std::max(1, bench.repeats / 4);
  for (const Size& size : sizes) {
    const int num_keyframes = size.keyframes;
    const int num_points = size.points;
    const SyntheticScene scene =
        MakeSyntheticScene(SceneOptions(num_keyframes, num_points, 0.05, 11, size.spacing));
    const BundleAdjustmentProblem problem = PerturbedLocalBA(scene, 5);
    for (BALinearSolver solver : {BALinearSolver::kDenseSchur, BALinearSolver::kSparseSchur}) {
      for (int threads : {1, 2}) {
        BundleAdjustmentOptions options;
        options.linear_solver = solver;
        options.num_threads = threads;
        std::vector<double> ms, cpu;
        BundleAdjustmentResult result;
        for (int r = 0; r < repeats; ++r) {
          const double cpu_start = CpuMs();
          result = BundleAdjustment(problem, options);
          cpu.push_back(CpuMs() - cpu_start);
          ms.push_back(result.summary.solve_ms);
        }
        const BundleAdjustmentSummary& s = result.summary;
        std::printf("%4d %6d %7.1f %7d %-28s %7zu %10.2f %8.2f %8.2f %8.2f %8.2f %8.2f %6d %7.3f\n",
                    num_keyframes, num_points, size.spacing, threads, s.linear_solver.c_str(), problem.observations.size(), Median(ms),
                    *std::min_element(ms.begin(), ms.end()), Median(cpu), s.preprocessor_ms, s.evaluation_ms,
                    s.linear_solver_ms, s.iterations, result.rms_pixel_error);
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
