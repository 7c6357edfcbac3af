#include "fwslam/optimization/synthetic_scene.h"

#include <cmath>

#include "ceres_support.h"

namespace fwslam {
namespace {


Vec3 GaussianVec3(double sigma, std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, sigma);
  const double x = normal(*rng);
  const double y = normal(*rng);
  const double z = normal(*rng);
  return {x, y, z};
}

void CheckOptions(const SyntheticSceneOptions& o) {
  constexpr const char* kWhere = "SyntheticSceneOptions";
  if (o.num_keyframes < 1 || o.num_points < 1) internal::Fail(kWhere, "needs keyframes and points");
  if (!(o.depth_min > 0) || !(o.depth_max >= o.depth_min)) internal::Fail(kWhere, "bad depth range");
  if (o.width <= 0 || o.height <= 0 || !(o.intrinsics.fx > 0) || !(o.intrinsics.fy > 0)) {
    internal::Fail(kWhere, "bad camera");
  }
  if (o.num_levels < 1 || !(o.scale_factor >= 1.0)) internal::Fail(kWhere, "bad pyramid");
  if (!(o.outlier_fraction >= 0 && o.outlier_fraction <= 1)) internal::Fail(kWhere, "bad outlier fraction");
}

}  // namespace

SE3 PerturbPose(const SE3& T_c_w, double rotation_sigma_rad, double translation_sigma,
                std::mt19937_64* rng) {
  SE3 delta = SE3::Identity();
  delta.linear() = ExpSO3(GaussianVec3(rotation_sigma_rad, rng));
  delta.translation() = GaussianVec3(translation_sigma, rng);
  return delta * T_c_w;
}

SyntheticScene MakeSyntheticScene(const SyntheticSceneOptions& options) {
  CheckOptions(options);
  std::mt19937_64 rng(options.seed);
  SyntheticScene scene;
  scene.intrinsics = options.intrinsics;
  scene.width = options.width;
  scene.height = options.height;

  // Cameras look north (world +y), x east, y down, flying east.
  Mat3 R_w_c_level;
  R_w_c_level.col(0) = Vec3(1, 0, 0);
  R_w_c_level.col(1) = Vec3(0, 0, -1);
  R_w_c_level.col(2) = Vec3(0, 1, 0);
  for (int k = 0; k < options.num_keyframes; ++k) {
    SE3 T_w_c = SE3::Identity();
    T_w_c.linear() = R_w_c_level * ExpSO3(GaussianVec3(options.rotation_jitter_deg * kDegToRad, &rng));
    T_w_c.translation() = Vec3(k * options.keyframe_spacing, 0.0, 0.0);
    scene.T_c_w.push_back(T_w_c.inverse());
  }

  std::uniform_int_distribution<int> pick_keyframe(0, options.num_keyframes - 1);
  std::uniform_real_distribution<double> pick_u(options.border, options.width - 1 - options.border);
  std::uniform_real_distribution<double> pick_v(options.border, options.height - 1 - options.border);
  std::uniform_real_distribution<double> pick_depth(options.depth_min, options.depth_max);
  for (int p = 0; p < options.num_points; ++p) {
    const int k = pick_keyframe(rng);
    const double u = pick_u(rng);
    const double v = pick_v(rng);
    const Vec3 p_c = pick_depth(rng) * options.intrinsics.Unproject(Vec2(u, v));
    scene.p_w.push_back(scene.T_c_w[k].inverse() * p_c);
  }

  std::uniform_int_distribution<int> pick_level(0, options.num_levels - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int k = 0; k < options.num_keyframes; ++k) {
    for (int p = 0; p < options.num_points; ++p) {
      const Vec3 p_c = scene.T_c_w[k] * scene.p_w[p];
      if (p_c.z() < options.depth_min * 0.5) continue;
      const Vec2 px = options.intrinsics.Project(p_c);
      if (px.x() < options.border || px.y() < options.border ||
          px.x() > options.width - 1 - options.border || px.y() > options.height - 1 - options.border) {
        continue;
      }
      SyntheticObservation obs;
      obs.keyframe = k;
      obs.point = p;
      obs.level = pick_level(rng);
      const double scale = std::pow(options.scale_factor, obs.level);
      obs.information = 1.0 / (scale * scale);
      const double noise_x = normal(rng);
      const double noise_y = normal(rng);
      obs.pixel = px + options.pixel_noise * scale * Vec2(noise_x, noise_y);
      if (unit(rng) < options.outlier_fraction) {
        obs.outlier = true;
        const double u = pick_u(rng);
        const double v = pick_v(rng);
        obs.pixel = Vec2(u, v);
      }
      scene.observations.push_back(obs);
    }
  }
  return scene;
}

BundleAdjustmentProblem MakeBundleAdjustmentProblem(const SyntheticScene& scene) {
  BundleAdjustmentProblem problem;
  problem.intrinsics = scene.intrinsics;
  for (const SE3& T : scene.T_c_w) problem.keyframes.push_back({T, false});
  for (const Vec3& p : scene.p_w) problem.points.push_back({p, false});
  for (const SyntheticObservation& obs : scene.observations) {
    problem.observations.push_back({obs.keyframe, obs.point, obs.pixel, obs.information});
  }
  return problem;
}

PoseOptimizationProblem MakePoseOptimizationProblem(const SyntheticScene& scene, int keyframe) {
  PoseOptimizationProblem problem;
  problem.intrinsics = scene.intrinsics;
  problem.T_c_w = scene.T_c_w.at(keyframe);
  for (const SyntheticObservation& obs : scene.observations) {
    if (obs.keyframe != keyframe) continue;
    problem.observations.push_back({obs.pixel, obs.information, scene.p_w[obs.point]});
  }
  return problem;
}

double RotationErrorDeg(const Mat3& R_a, const Mat3& R_b) {
  return LogSO3(R_a * R_b.transpose()).norm() / kDegToRad;
}

}  // namespace fwslam
