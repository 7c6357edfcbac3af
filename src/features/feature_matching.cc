#include "fwslam/features/feature_matching.h"

#include <algorithm>
#include <cmath>

#include "fwslam/core/error.h"
#include "fwslam/core/nearest_two.h"
#include "fwslam/features/descriptor.h"
#include "fwslam/geometry/two_view_geometry.h"

namespace fwslam {
namespace {

// The ratio test on one query's nearest two candidates.
bool Passes(const NearestTwo& c, int max_distance, float ratio) {
  return c.HasBest() && c.best <= max_distance && static_cast<float>(c.best) < ratio * static_cast<float>(c.second);
}

// Keeps, for every target, only the query with the lowest distance (ties: lowest
// query index); then drops matches off the dominant rotation. Returns the
// surviving query -> target map.
std::vector<int> ResolveMatches(const std::vector<NearestTwo>& candidates, size_t num_targets,
                                const std::vector<cv::KeyPoint>& keypoints1,
                                const std::vector<cv::KeyPoint>& keypoints2, bool check_orientation,
                                int max_distance, float ratio) {
  std::vector<int> owner(num_targets, -1);
  for (size_t i1 = 0; i1 < candidates.size(); ++i1) {
    const NearestTwo& c = candidates[i1];
    if (!Passes(c, max_distance, ratio)) continue;
    int& current = owner[c.best_index];
    if (current < 0 || c.best < candidates[static_cast<size_t>(current)].best) current = static_cast<int>(i1);
  }
  std::vector<int> matches12(candidates.size(), -1);
  for (size_t i2 = 0; i2 < owner.size(); ++i2) {
    if (owner[i2] >= 0) matches12[static_cast<size_t>(owner[i2])] = static_cast<int>(i2);
  }
  if (check_orientation) {
    RotationHistogram histogram;
    for (size_t i1 = 0; i1 < matches12.size(); ++i1) {
      if (matches12[i1] < 0) continue;
      histogram.Add(keypoints2[static_cast<size_t>(matches12[i1])].angle - keypoints1[i1].angle,
                    static_cast<int>(i1));
    }
    for (int i1 : histogram.Rejected()) matches12[static_cast<size_t>(i1)] = -1;
  }
  return matches12;
}

void CheckDescriptors(const cv::Mat& descriptors, size_t count, const char* which) {
  if (descriptors.type() != CV_8U || descriptors.cols != kDescriptorBytes ||
      descriptors.rows != static_cast<int>(count)) {
    throw Error(std::string("feature matching: ") + which + " must be N x 32 CV_8U, one row per keypoint");
  }
}

}  // namespace

KeypointGrid::KeypointGrid(const std::vector<cv::KeyPoint>& keypoints, cv::Size image_size, float cell_size_px)
    : keypoints_(&keypoints), cell_size_(cell_size_px) {
  if (!(cell_size_px > 0.f) || image_size.width <= 0 || image_size.height <= 0)
    throw Error("KeypointGrid: cell size and image size must be positive");
  cols_ = std::max(1, static_cast<int>(std::ceil(image_size.width / cell_size_)));
  rows_ = std::max(1, static_cast<int>(std::ceil(image_size.height / cell_size_)));
  cells_.resize(static_cast<size_t>(cols_ * rows_));
  min_x_ = min_y_ = 0.f;
  max_x_ = cols_ * cell_size_;
  max_y_ = rows_ * cell_size_;
  for (size_t i = 0; i < keypoints.size(); ++i) {
    min_x_ = std::min(min_x_, keypoints[i].pt.x);
    max_x_ = std::max(max_x_, keypoints[i].pt.x);
    min_y_ = std::min(min_y_, keypoints[i].pt.y);
    max_y_ = std::max(max_y_, keypoints[i].pt.y);
    const int cx = std::clamp(static_cast<int>(std::floor(keypoints[i].pt.x / cell_size_)), 0, cols_ - 1);
    const int cy = std::clamp(static_cast<int>(std::floor(keypoints[i].pt.y / cell_size_)), 0, rows_ - 1);
    cells_[static_cast<size_t>(cy * cols_ + cx)].push_back(static_cast<int>(i));
  }
}

void KeypointGrid::FeaturesInArea(float cx, float cy, float radius, int min_level, int max_level,
                                  std::vector<int>* indices) const {
  indices->clear();
  const int x0 = std::clamp(static_cast<int>(std::floor((cx - radius) / cell_size_)), 0, cols_ - 1);
  const int x1 = std::clamp(static_cast<int>(std::floor((cx + radius) / cell_size_)), 0, cols_ - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor((cy - radius) / cell_size_)), 0, rows_ - 1);
  const int y1 = std::clamp(static_cast<int>(std::floor((cy + radius) / cell_size_)), 0, rows_ - 1);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      for (int i : cells_[static_cast<size_t>(y * cols_ + x)]) {
        const cv::KeyPoint& k = (*keypoints_)[static_cast<size_t>(i)];
        if (k.octave < min_level || (max_level >= 0 && k.octave > max_level)) continue;
        if (std::abs(k.pt.x - cx) < radius && std::abs(k.pt.y - cy) < radius) indices->push_back(i);
      }
    }
  }
  std::sort(indices->begin(), indices->end());
}

void KeypointGrid::CellsNearLine(const Vec3& line, float band_px, std::vector<int>* indices) const {
  indices->clear();
  const double norm = std::hypot(line.x(), line.y());
  if (!(norm > 0.0)) return;
  const double a = line.x() / norm, b = line.y() / norm, c = line.z() / norm;
  // Walk the dominant axis; per column (or row) of cells the band spans an
  // interval along the other axis.
  const bool walk_x = std::abs(b) >= std::abs(a);
  const int steps = walk_x ? cols_ : rows_;
  const int span = walk_x ? rows_ : cols_;
  const double p = walk_x ? a : b, q = walk_x ? b : a;  // p * u + q * v + c = 0, walking u.
  // The edge cells also hold the keypoints beyond the grid (clamped there).
  const double u_min = walk_x ? min_x_ : min_y_, u_max = walk_x ? max_x_ : max_y_;
  const double v_min = walk_x ? min_y_ : min_x_, v_max = walk_x ? max_y_ : max_x_;
  for (int s = 0; s < steps; ++s) {
    const double u0 = s == 0 ? u_min : s * cell_size_;
    const double u1 = s == steps - 1 ? u_max : (s + 1) * cell_size_;
    const double va = (-c - p * u0) / q, vb = (-c - p * u1) / q;
    const double half = band_px / std::abs(q);
    const int lo = std::clamp(static_cast<int>(std::floor((std::min(va, vb) - half) / cell_size_)), 0, span - 1);
    const int hi = std::clamp(static_cast<int>(std::floor((std::max(va, vb) + half) / cell_size_)), 0, span - 1);
    // Bands wholly before or past the grid along v touch no cell.
    if (std::max(va, vb) + half < v_min || std::min(va, vb) - half > v_max) continue;
    for (int t = lo; t <= hi; ++t) {
      const int cell = walk_x ? t * cols_ + s : s * cols_ + t;
      const std::vector<int>& members = cells_[static_cast<size_t>(cell)];
      indices->insert(indices->end(), members.begin(), members.end());
    }
  }
}

void InitializationMatchOptions::Check() const {
  if (!(window_radius_px > 0.f)) throw Error("InitializationMatchOptions: window_radius_px must be > 0");
  if (min_level < 0 || (max_level >= 0 && max_level < min_level))
    throw Error("InitializationMatchOptions: need 0 <= min_level <= max_level (or max_level < 0)");
  if (max_distance < 0 || max_distance > 256) throw Error("InitializationMatchOptions: max_distance must be in [0, 256]");
  if (!(ratio > 0.f && ratio <= 1.f)) throw Error("InitializationMatchOptions: ratio must be in (0, 1]");
}

void EpipolarMatchOptions::Check() const {
  if (max_distance < 0 || max_distance > 256) throw Error("EpipolarMatchOptions: max_distance must be in [0, 256]");
  if (!(ratio > 0.f && ratio <= 1.f)) throw Error("EpipolarMatchOptions: ratio must be in (0, 1]");
  if (!(epipolar_chi2 > 0.0)) throw Error("EpipolarMatchOptions: epipolar_chi2 must be > 0");
  if (min_epipole_distance_px < 0.0) throw Error("EpipolarMatchOptions: min_epipole_distance_px must be >= 0");
}

int SearchForInitialization(const std::vector<cv::KeyPoint>& keypoints1, const cv::Mat& descriptors1,
                            const KeypointGrid& grid2, const cv::Mat& descriptors2,
                            const InitializationMatchOptions& options,
                            std::vector<cv::Point2f>* search_positions, std::vector<int>* matches12) {
  options.Check();
  const std::vector<cv::KeyPoint>& keypoints2 = grid2.Keypoints();
  CheckDescriptors(descriptors1, keypoints1.size(), "descriptors1");
  CheckDescriptors(descriptors2, keypoints2.size(), "descriptors2");
  if (search_positions->size() != keypoints1.size())
    throw Error("SearchForInitialization: search_positions must hold one position per keypoint of image 1");

  std::vector<NearestTwo> candidates(keypoints1.size());
  std::vector<int> window;
  for (size_t i1 = 0; i1 < keypoints1.size(); ++i1) {
    const int level = keypoints1[i1].octave;
    if (level < options.min_level || (options.max_level >= 0 && level > options.max_level)) continue;
    const cv::Point2f& centre = (*search_positions)[i1];
    grid2.FeaturesInArea(centre.x, centre.y, options.window_radius_px, options.min_level, options.max_level,
                         &window);
    const uint8_t* d1 = descriptors1.ptr<uint8_t>(static_cast<int>(i1));
    for (int i2 : window) candidates[i1].Offer(DescriptorDistance(d1, descriptors2.ptr<uint8_t>(i2)), static_cast<size_t>(i2));
  }
  *matches12 = ResolveMatches(candidates, keypoints2.size(), keypoints1, keypoints2, options.check_orientation,
                              options.max_distance, options.ratio);
  int count = 0;
  for (size_t i1 = 0; i1 < matches12->size(); ++i1) {
    const int i2 = (*matches12)[i1];
    if (i2 < 0) continue;
    (*search_positions)[i1] = keypoints2[static_cast<size_t>(i2)].pt;
    ++count;
  }
  return count;
}

std::vector<std::pair<int, int>> SearchEpipolar(const std::vector<cv::KeyPoint>& keypoints1,
                                                const cv::Mat& descriptors1, const KeypointGrid& grid2,
                                                const cv::Mat& descriptors2, const Mat3& F12,
                                                const std::vector<float>& level_sigma2,
                                                const EpipolarMatchOptions& options,
                                                const std::vector<bool>& usable1,
                                                const std::vector<bool>& usable2) {
  options.Check();
  const std::vector<cv::KeyPoint>& keypoints2 = grid2.Keypoints();
  CheckDescriptors(descriptors1, keypoints1.size(), "descriptors1");
  CheckDescriptors(descriptors2, keypoints2.size(), "descriptors2");
  if ((!usable1.empty() && usable1.size() != keypoints1.size()) ||
      (!usable2.empty() && usable2.size() != keypoints2.size()))
    throw Error("SearchEpipolar: usable masks must be empty or one flag per keypoint");
  if (level_sigma2.empty()) throw Error("SearchEpipolar: level_sigma2 is empty");
  const float max_sigma2 = *std::max_element(level_sigma2.begin(), level_sigma2.end());
  const float band = static_cast<float>(std::sqrt(options.epipolar_chi2 * max_sigma2));

  // Epipole in image 2: the right null vector of F12 (F12 e2 = 0).
  const Eigen::JacobiSVD<Mat3> svd(F12, Eigen::ComputeFullV);
  const Vec3 e2 = svd.matrixV().col(2);
  const bool epipole_finite = std::abs(e2.z()) > 1e-12 * e2.norm();
  const Vec2 epipole = epipole_finite ? Vec2(e2.head<2>() / e2.z()) : Vec2::Zero();

  std::vector<NearestTwo> candidates(keypoints1.size());
  std::vector<int> near_line;
  for (size_t i1 = 0; i1 < keypoints1.size(); ++i1) {
    if (!usable1.empty() && !usable1[i1]) continue;
    const Vec2 x1(keypoints1[i1].pt.x, keypoints1[i1].pt.y);
    const Vec3 line = F12.transpose() * x1.homogeneous();
    const double line_norm2 = line.x() * line.x() + line.y() * line.y();
    if (!(line_norm2 > 0.0)) continue;
    grid2.CellsNearLine(line, band, &near_line);
    const uint8_t* d1 = descriptors1.ptr<uint8_t>(static_cast<int>(i1));
    for (int i2 : near_line) {
      if (!usable2.empty() && !usable2[static_cast<size_t>(i2)]) continue;
      const cv::KeyPoint& k2 = keypoints2[static_cast<size_t>(i2)];
      const size_t level = static_cast<size_t>(std::clamp(k2.octave, 0, static_cast<int>(level_sigma2.size()) - 1));
      const double residual = line.dot(Vec3(k2.pt.x, k2.pt.y, 1.0));
      if (residual * residual >= options.epipolar_chi2 * level_sigma2[level] * line_norm2) continue;
      if (epipole_finite) {
        const double dx = k2.pt.x - epipole.x(), dy = k2.pt.y - epipole.y();
        const double min_distance2 =
            options.min_epipole_distance_px * options.min_epipole_distance_px * std::sqrt(level_sigma2[level]);
        if (dx * dx + dy * dy < min_distance2) continue;
      }
      candidates[i1].Offer(DescriptorDistance(d1, descriptors2.ptr<uint8_t>(i2)), static_cast<size_t>(i2));
    }
  }
  const std::vector<int> matches12 =
      ResolveMatches(candidates, keypoints2.size(), keypoints1, keypoints2, options.check_orientation,
                     options.max_distance, options.ratio);
  std::vector<std::pair<int, int>> matches;
  for (size_t i1 = 0; i1 < matches12.size(); ++i1) {
    if (matches12[i1] >= 0) matches.emplace_back(static_cast<int>(i1), matches12[i1]);
  }
  return matches;
}

}  // namespace fwslam
