// ORBmatcher's searches between two views without a map point to project:
// epipolar search for triangulation and the windowed search of initialization.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "fwslam/core/error.h"
#include "fwslam/core/nearest_two.h"
#include "fwslam/features/descriptor.h"
#include "fwslam/geometry/two_view_geometry.h"
#include "fwslam/matching/orb_matcher.h"

namespace fwslam {

namespace {

// Slack (pixels) added to the band the buckets are collected over, so that
// floating-point rounding near the band's edge never drops a candidate the
// exact gate would accept.
constexpr double kBandMarginPx = 1.0;

/// A free keypoint of the second view, packed for the band scan.
struct BucketMember {
  float x, y;  ///< Undistorted pixel (the same floats as the keypoint's).
  int level;
  size_t index;  ///< Keypoint index in the view.
};

/// The free keypoints of one view in square buckets, so that an epipolar
/// search visits only the buckets its band crosses instead of every keypoint.
class EpipolarBuckets {
 public:
  /// Buckets sized to hold about `keypoints_per_cell` keypoints each on
  /// average (the scan's cost balances empty buckets visited against spare
  /// candidates compared), but never narrower than `min_cell_px`.
  EpipolarBuckets(const FeatureSet& features, const std::vector<size_t>& indices, double keypoints_per_cell,
                  double min_cell_px) {
    if (indices.empty()) return;
    double max_x = -std::numeric_limits<double>::infinity(), max_y = max_x;
    min_x_ = min_y_ = std::numeric_limits<double>::infinity();
    for (size_t i : indices) {
      const cv::Point2f& p = features.UndistortedKeypoint(i).pt;
      min_x_ = std::min(min_x_, static_cast<double>(p.x));
      min_y_ = std::min(min_y_, static_cast<double>(p.y));
      max_x = std::max(max_x, static_cast<double>(p.x));
      max_y = std::max(max_y, static_cast<double>(p.y));
    }
    const double area = std::max(1.0, (max_x - min_x_) * (max_y - min_y_));
    cell_px_ = std::max(min_cell_px, std::sqrt(area * keypoints_per_cell / static_cast<double>(indices.size())));
    cols_ = static_cast<int>((max_x - min_x_) / cell_px_) + 1;
    rows_ = static_cast<int>((max_y - min_y_) / cell_px_) + 1;
    // Counting sort into one flat array: cell c holds cell_start_[c] .. [c + 1].
    cell_start_.assign(static_cast<size_t>(cols_ * rows_) + 1, 0);
    std::vector<int> cell_of(indices.size());
    for (size_t k = 0; k < indices.size(); ++k) {
      const cv::Point2f& p = features.UndistortedKeypoint(indices[k]).pt;
      cell_of[k] = Row(p.y) * cols_ + Col(p.x);
      ++cell_start_[static_cast<size_t>(cell_of[k]) + 1];
    }
    for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    members_.resize(indices.size());
    std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (size_t k = 0; k < indices.size(); ++k) {
      const cv::KeyPoint& kp = features.UndistortedKeypoint(indices[k]);
      members_[static_cast<size_t>(fill[static_cast<size_t>(cell_of[k])]++)] = {kp.pt.x, kp.pt.y, kp.octave,
                                                                                indices[k]};
    }
  }

  /// The axis a line's buckets are walked along: x (true) where the line is
  /// closer to horizontal, else y.
  static bool WalksAlongX(const Vec3& line) { return std::abs(line.y()) >= std::abs(line.x()); }

  /// Calls visit(member) once for every keypoint in a bucket that the band
  /// |a x + b y + c| <= half_width of the unit-normal line (a, b, c) overlaps
  /// within [u_min, u_max] of the walking axis' pixel coordinate (a superset
  /// of the keypoints in that part of the band).
  template <typename Visit>
  void ForEachNearLine(const Vec3& line, double half_width, double u_min, double u_max, Visit&& visit) const {
    if (members_.empty()) return;
    // Walk the buckets along the line's dominant axis: per column (or row) of
    // buckets, the band covers a contiguous run of rows (or columns).
    const bool along_x = WalksAlongX(line);
    const double u_coef = along_x ? line.x() : line.y(), v_coef = along_x ? line.y() : line.x();
    const double u_origin = along_x ? min_x_ : min_y_, v_origin = along_x ? min_y_ : min_x_;
    const int num_u = along_x ? cols_ : rows_, num_v = along_x ? rows_ : cols_;
    // In bucket units: the line's v at the strip's start and its change per strip.
    const double slope = -u_coef / v_coef;
    const double v_at_origin = (-(u_coef * u_origin + line.z()) / v_coef - v_origin) / cell_px_;
    const double slack = half_width / std::abs(v_coef) / cell_px_;
    // Clamped as doubles: the bounds may be infinite.
    const int u_first = static_cast<int>(std::clamp(std::floor((u_min - u_origin) / cell_px_), 0.0, double(num_u)));
    const int u_last =
        static_cast<int>(std::clamp(std::floor((u_max - u_origin) / cell_px_), -1.0, double(num_u - 1)));
    for (int u = u_first; u <= u_last; ++u) {
      const double va = v_at_origin + slope * u, vb = va + slope;
      // Clamped as doubles: a line far outside the buckets gives huge v.
      const int first = static_cast<int>(std::clamp(std::floor(std::min(va, vb) - slack), 0.0, double(num_v)));
      const int last = static_cast<int>(std::clamp(std::floor(std::max(va, vb) + slack), -1.0, double(num_v - 1)));
      for (int v = first; v <= last; ++v) {
        const size_t cell = static_cast<size_t>(along_x ? v * cols_ + u : u * cols_ + v);
        for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) visit(members_[static_cast<size_t>(k)]);
      }
    }
  }

 private:
  int Col(double x) const { return std::min(cols_ - 1, static_cast<int>((x - min_x_) / cell_px_)); }
  int Row(double y) const { return std::min(rows_ - 1, static_cast<int>((y - min_y_) / cell_px_)); }

  double cell_px_ = 1;
  double min_x_ = 0, min_y_ = 0;
  int cols_ = 0, rows_ = 0;
  std::vector<int> cell_start_;
  std::vector<BucketMember> members_;
};

}  // namespace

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
  // The widest band any level allows (the exact per-level gate is applied to
  // every candidate below), plus a margin for rounding.
  double max_sigma2 = 0;
  for (double sigma2 : pyramid2.level_sigma2) max_sigma2 = std::max(max_sigma2, sigma2);
  const double band_half_width = std::sqrt(options_.epipolar_chi2 * max_sigma2) + kBandMarginPx;
  // Per level: the band's half-width, by which the segment is extended too.
  std::vector<double> band_pad;
  for (double sigma2 : pyramid2.level_sigma2) band_pad.push_back(std::sqrt(options_.epipolar_chi2 * sigma2));
  const EpipolarBuckets buckets(f2, free2, options_.triangulation_keypoints_per_cell, band_half_width);

  // Epipole in image 2: the projection of camera 1's centre.
  const SE3 T_2_1 = kf2.T_c_w() * kf1.T_w_c();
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
    // Only the part of the line where the point would be in front of both
    // cameras (padded by the band for keypoints near its ends).
    const bool along_x = EpipolarBuckets::WalksAlongX(line);
    const EpipolarSegment segment = EpipolarSegmentOfRay(f1.Intrinsics().Unproject(Vec2(kp1.pt.x, kp1.pt.y)), T_2_1,
                                                         f2.Intrinsics(), along_x ? 0 : 1);
    if (segment.empty) continue;
    const uint8_t* d1 = f1.Descriptor(i1);
    NearestTwo nearest;
    buckets.ForEachNearLine(line / std::sqrt(norm2), band_half_width, segment.lo - band_half_width,
                            segment.hi + band_half_width, [&](const BucketMember& kp2) {
      const auto level = static_cast<size_t>(kp2.level);
      const double u = along_x ? kp2.x : kp2.y;
      if (u < segment.lo - band_pad[level] || u > segment.hi + band_pad[level]) return;
      const double residual = line.x() * kp2.x + line.y() * kp2.y + line.z();
      if (residual * residual > options_.epipolar_chi2 * pyramid2.level_sigma2[level] * norm2) return;
      const size_t i2 = kp2.index;
      if (has_epipole) {
        const double ex = kp2.x - epipole.x(), ey = kp2.y - epipole.y();
        const double min_distance = options_.epipole_min_distance_px * pyramid2.scale_factors[level];
        if (ex * ex + ey * ey < min_distance * min_distance) return;
      }
      nearest.Offer(DescriptorDistance(d1, f2.Descriptor(i2)), i2);
    });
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
