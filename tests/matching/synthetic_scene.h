#pragma once
// Synthetic matching scenes: random 3D points with a true descriptor, a
// level-0 detection distance and a texture angle; views of them render
// keypoints at the projected pixel (plus noise), at the level the distance
// implies, with a few descriptor bits flipped, among random distractors.

#include <cmath>
#include <random>
#include <vector>

#include "../map/map_test_helpers.h"
#include "fwslam/map/frame.h"

namespace fwslam::test {

struct ScenePoint {
  Vec3 position;
  cv::Mat descriptor;       ///< True 1 x 32 descriptor.
  double level0_distance;   ///< Farthest distance at which it is detected at level 0.
  float angle_deg;          ///< Keypoint orientation in an unrotated view.
};

struct SceneOptions {
  int num_points = 600;
  double noise_px = 1.0;          ///< Keypoint position noise (sigma, level-0 pixels, x level scale).
  int max_flipped_bits = 16;      ///< Each view flips 0..max bits of the true descriptor.
  double distractor_fraction = 1.0;
  double angle_noise_deg = 2.0;
  /// A point's level-0 detection distance is its distance from the origin times
  /// 1.2^u, u uniform in [min, max]: sets the spread of pyramid levels.
  double level_exponent_min = -0.5;
  double level_exponent_max = 3.5;
  /// Fraction of visible points that get a look-alike keypoint within
  /// confuser_offset_px at the same level (repeated texture): the true
  /// descriptor with confuser_bits_min..max bits flipped.
  double confuser_fraction = 0.3;
  double confuser_offset_px = 2.0;
  int confuser_bits_min = 30;
  int confuser_bits_max = 45;
};

/// Level at which a point is detected from `distance`: the smallest level
/// whose scale brings it back to the level-0 detection distance.
inline int TrueLevel(const ScenePoint& point, double distance, const ScalePyramid& pyramid) {
  const double ratio = point.level0_distance / distance;
  const int level = static_cast<int>(std::ceil(std::log(ratio) / std::log(pyramid.ScaleFactor()) - 1e-9));
  return std::clamp(level, 0, pyramid.NumLevels() - 1);
}

inline std::vector<ScenePoint> MakeScene(std::mt19937& rng, const SceneOptions& options) {
  std::uniform_real_distribution<double> ux(-4, 4), uy(-2.5, 2.5), uz(5, 12), angle(0, 360);
  std::uniform_real_distribution<double> levels(options.level_exponent_min, options.level_exponent_max);
  std::vector<ScenePoint> points;
  for (int i = 0; i < options.num_points; ++i) {
    ScenePoint point;
    point.position = Vec3(ux(rng), uy(rng), uz(rng));
    point.descriptor = RandomDescriptor(rng);
    // Distances are ~5-12 m from cameras near the origin.
    point.level0_distance = point.position.norm() * std::pow(1.2, levels(rng));
    point.angle_deg = static_cast<float>(angle(rng));
    points.push_back(point);
  }
  return points;
}

/// A rendered view: keypoint index of each scene point (-1 if not visible).
struct SceneView {
  std::vector<cv::KeyPoint> keypoints;
  std::vector<cv::Mat> descriptors;
  std::vector<int> keypoint_of_point;
  std::vector<int> point_of_keypoint;  ///< -1 for distractors and confusers.
  /// Like point_of_keypoint, but a confuser maps to the point it imitates.
  std::vector<int> source_point_of_keypoint;
};

/// Renders the scene from T_c_w; `roll_deg` is added to every keypoint angle
/// (an in-plane image rotation between views).
inline SceneView RenderView(const std::vector<ScenePoint>& scene, const SE3& T_c_w, std::mt19937& rng,
                            const SceneOptions& options, float roll_deg = 0.f,
                            const ScalePyramid& pyramid = ScalePyramid::Make(8, 1.2)) {
  const PinholeIntrinsics K = TestIntrinsics();
  std::normal_distribution<double> noise(0, 1);
  std::normal_distribution<float> angle_noise(0, static_cast<float>(options.angle_noise_deg));
  std::uniform_int_distribution<int> flips(0, options.max_flipped_bits);
  std::uniform_int_distribution<int> confuser_flips(options.confuser_bits_min, options.confuser_bits_max);
  std::uniform_real_distribution<double> unit(0, 1), direction(0, 2 * M_PI);
  std::vector<cv::KeyPoint> confusers;
  std::vector<cv::Mat> confuser_descriptors;
  std::vector<int> confuser_sources;
  SceneView view;
  view.keypoint_of_point.assign(scene.size(), -1);
  const Vec3 center = T_c_w.inverse().translation();
  for (size_t p = 0; p < scene.size(); ++p) {
    const Vec3 p_c = T_c_w * scene[p].position;
    if (p_c.z() <= 0.1) continue;
    const int level = TrueLevel(scene[p], (scene[p].position - center).norm(), pyramid);
    const double sigma = options.noise_px * pyramid.scale_factors[static_cast<size_t>(level)];
    const Vec2 px = K.Project(p_c) + sigma * Vec2(noise(rng), noise(rng));
    if (px.x() < 0 || px.x() >= kTestWidth || px.y() < 0 || px.y() >= kTestHeight) continue;
    view.keypoint_of_point[p] = static_cast<int>(view.keypoints.size());
    view.point_of_keypoint.push_back(static_cast<int>(p));
    view.source_point_of_keypoint.push_back(static_cast<int>(p));
    view.keypoints.push_back(MakeKeypoint(px.x(), px.y(), level, scene[p].angle_deg + roll_deg + angle_noise(rng)));
    view.descriptors.push_back(FlipBits(scene[p].descriptor, flips(rng), rng));
    if (unit(rng) < options.confuser_fraction) {
      const double theta = direction(rng);
      const Vec2 near = px + options.confuser_offset_px * Vec2(std::cos(theta), std::sin(theta));
      confusers.push_back(MakeKeypoint(near.x(), near.y(), level, view.keypoints.back().angle));
      confuser_descriptors.push_back(FlipBits(scene[p].descriptor, confuser_flips(rng), rng));
      confuser_sources.push_back(static_cast<int>(p));
    }
  }
  for (size_t c = 0; c < confusers.size(); ++c) {
    view.point_of_keypoint.push_back(-1);
    view.source_point_of_keypoint.push_back(confuser_sources[c]);
    view.keypoints.push_back(confusers[c]);
    view.descriptors.push_back(confuser_descriptors[c]);
  }
  std::uniform_real_distribution<double> ux(0, kTestWidth), uy(0, kTestHeight), angle(0, 360);
  std::uniform_int_distribution<int> level(0, pyramid.NumLevels() - 1);
  const size_t distractors = static_cast<size_t>(options.distractor_fraction * static_cast<double>(view.keypoints.size()));
  for (size_t d = 0; d < distractors; ++d) {
    view.point_of_keypoint.push_back(-1);
    view.source_point_of_keypoint.push_back(-1);
    view.keypoints.push_back(MakeKeypoint(ux(rng), uy(rng), level(rng), static_cast<float>(angle(rng))));
    view.descriptors.push_back(RandomDescriptor(rng));
  }
  return view;
}

inline Frame ViewFrame(uint64_t id, const SceneView& view, const SE3& T_c_w) {
  return MakeFrame(id, view.keypoints, view.descriptors, T_c_w);
}

}  // namespace fwslam::test
