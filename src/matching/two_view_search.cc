// ORBmatcher's searches between two views without a map point to project:
// epipolar search for triangulation and the windowed search of initialization.

#include <limits>
#include <string>

#include "fwslam/core/error.h"
#include "fwslam/core/nearest_two.h"
#include "fwslam/features/descriptor.h"
#include "fwslam/matching/orb_matcher.h"

namespace fwslam {

Mat3 ORBmatcher::ComputeF12(const KeyFrame& kf1, const KeyFrame& kf2) {
  // x1 ~ K1 (R12 X2 + t12) with T_1_2 = T_1_w T_w_2, so the essential matrix
  // [t12]x R12 gives x1n^T E x2n = 0 and F12 = K1^-T E K2^-1.
  const SE3 T_1_2 = kf1.T_c_w() * kf2.T_w_c();
  const Mat3 E = Skew(T_1_2.translation()) * T_1_2.linear();
  return kf1.Intrinsics().Kinv().transpose() * E * kf2.Intrinsics().Kinv();
}

std::vector<std::pair<size_t, size_t>> ORBmatcher::SearchForTriangulation(const KeyFrame& kf1,
                                                                          const KeyFrame& kf2,
                                                                          const Mat3& F12) const {
  const FeatureSet& f1 = kf1.Features();
  const FeatureSet& f2 = kf2.Features();
  const ScalePyramid& pyramid2 = f2.Pyramid();
  auto free_keypoints = [](const KeyFrame& kf) {
    std::vector<size_t> free;
    const std::vector<std::shared_ptr<MapPoint>> points = kf.GetMapPointMatches();
    for (size_t i = 0; i < points.size(); ++i) {
      if (!points[i] || points[i]->IsBad()) free.push_back(i);
    }
    return free;
  };
  const std::vector<size_t> free1 = free_keypoints(kf1);
  const std::vector<size_t> free2 = free_keypoints(kf2);

  // Epipole in image 2: the projection of camera 1's centre.
  const Vec3 c1_in_2 = kf2.T_c_w() * kf1.CameraCenter();
  const bool has_epipole = c1_in_2.z() > 0;
  const Vec2 epipole = has_epipole ? f2.Intrinsics().Project(c1_in_2) : Vec2::Zero();

  // For each kp1 the best kp2 on its epipolar line; then one-to-one on kp2.
  constexpr int kNone = -1;
  std::vector<int> best_for_2(f2.NumFeatures(), kNone);
  std::vector<int> best_distance_2(f2.NumFeatures(), std::numeric_limits<int>::max());
  for (size_t i1 : free1) {
    const cv::KeyPoint& kp1 = f1.UndistortedKeypoint(i1);
    const Vec3 line = F12.transpose() * Vec3(kp1.pt.x, kp1.pt.y, 1.0);
    const double norm2 = line.x() * line.x() + line.y() * line.y();
    if (!(norm2 > 0)) continue;
    const uint8_t* d1 = f1.Descriptor(i1);
    NearestTwo nearest;
    for (size_t i2 : free2) {
      const cv::KeyPoint& kp2 = f2.UndistortedKeypoint(i2);
      const double residual = line.x() * kp2.pt.x + line.y() * kp2.pt.y + line.z();
      const auto level = static_cast<size_t>(kp2.octave);
      if (residual * residual > options_.epipolar_chi2 * pyramid2.level_sigma2[level] * norm2) continue;
      if (has_epipole) {
        const double ex = kp2.pt.x - epipole.x(), ey = kp2.pt.y - epipole.y();
        const double min_distance = options_.epipole_min_distance_px * pyramid2.scale_factors[level];
        if (ex * ex + ey * ey < min_distance * min_distance) continue;
      }
      nearest.Offer(DescriptorDistance(d1, f2.Descriptor(i2)), i2);
    }
    if (nearest.best > options_.low_threshold) continue;
    if (nearest.HasSecond() && nearest.best > options_.pair_nn_ratio * nearest.second) continue;
    if (nearest.best < best_distance_2[nearest.best_index]) {
      best_distance_2[nearest.best_index] = nearest.best;
      best_for_2[nearest.best_index] = static_cast<int>(i1);
    }
  }

  std::vector<int> match_of_1(f1.NumFeatures(), kNone);
  for (size_t i2 = 0; i2 < best_for_2.size(); ++i2) {
    if (best_for_2[i2] != kNone) match_of_1[static_cast<size_t>(best_for_2[i2])] = static_cast<int>(i2);
  }
  std::vector<std::pair<size_t, size_t>> pairs;
  std::vector<float> angle_differences;
  for (size_t i1 = 0; i1 < match_of_1.size(); ++i1) {
    if (match_of_1[i1] == kNone) continue;
    const size_t i2 = static_cast<size_t>(match_of_1[i1]);
    pairs.emplace_back(i1, i2);
    angle_differences.push_back(f2.UndistortedKeypoint(i2).angle - f1.UndistortedKeypoint(i1).angle);
  }
  std::vector<int> rejected = RejectedByOrientation(angle_differences);
  std::vector<char> drop(pairs.size(), 0);
  for (int r : rejected) drop[static_cast<size_t>(r)] = 1;
  std::vector<std::pair<size_t, size_t>> kept;
  for (size_t m = 0; m < pairs.size(); ++m) {
    if (!drop[m]) kept.push_back(pairs[m]);
  }
  return kept;
}

std::vector<int> ORBmatcher::SearchForInitialization(const Frame& first, const Frame& second,
                                                     std::vector<Vec2>* previous_positions,
                                                     double window_px) const {
  if (!previous_positions || previous_positions->size() != first.NumFeatures()) {
    throw Error("ORBmatcher::SearchForInitialization: need one previous position per keypoint of the first frame");
  }
  constexpr int kNone = -1;
  std::vector<int> matches12(first.NumFeatures(), kNone);
  std::vector<int> matches21(second.NumFeatures(), kNone);
  std::vector<int> distance21(second.NumFeatures(), std::numeric_limits<int>::max());
  for (size_t i1 = 0; i1 < first.NumFeatures(); ++i1) {
    if (first.UndistortedKeypoint(i1).octave != 0) continue;
    const Vec2& previous = (*previous_positions)[i1];
    NearestTwo nearest;
    for (size_t i2 : second.GetFeaturesInArea(previous.x(), previous.y(), window_px, 0, 0)) {
      nearest.Offer(DescriptorDistance(first.Descriptor(i1), second.Descriptor(i2)), i2);
    }
    if (nearest.best > options_.low_threshold) continue;
    if (nearest.HasSecond() && nearest.best > options_.pair_nn_ratio * nearest.second) continue;
    const size_t i2 = nearest.best_index;
    if (nearest.best >= distance21[i2]) continue;  // kp2 already has a closer partner.
    if (matches21[i2] != kNone) matches12[static_cast<size_t>(matches21[i2])] = kNone;
    matches12[i1] = static_cast<int>(i2);
    matches21[i2] = static_cast<int>(i1);
    distance21[i2] = nearest.best;
  }

  std::vector<size_t> matched;
  std::vector<float> angle_differences;
  for (size_t i1 = 0; i1 < matches12.size(); ++i1) {
    if (matches12[i1] == kNone) continue;
    matched.push_back(i1);
    angle_differences.push_back(second.UndistortedKeypoint(static_cast<size_t>(matches12[i1])).angle -
                                first.UndistortedKeypoint(i1).angle);
  }
  for (int rejected : RejectedByOrientation(angle_differences)) matches12[matched[static_cast<size_t>(rejected)]] = kNone;
  for (size_t i1 = 0; i1 < matches12.size(); ++i1) {
    if (matches12[i1] == kNone) continue;
    const cv::Point2f& pt = second.UndistortedKeypoint(static_cast<size_t>(matches12[i1])).pt;
    (*previous_positions)[i1] = Vec2(pt.x, pt.y);
  }
  return matches12;
}

}  // namespace fwslam
