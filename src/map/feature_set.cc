#include "fwslam/map/feature_set.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "fwslam/core/error.h"
#include "fwslam/features/descriptor.h"

namespace fwslam {

ScalePyramid ScalePyramid::Make(int num_levels, double scale_factor) {
  if (num_levels < 1 || !(scale_factor >= 1.0)) {
    throw Error("ScalePyramid: need num_levels >= 1 and scale_factor >= 1");
  }
  ScalePyramid pyramid;
  double scale = 1.0;
  for (int level = 0; level < num_levels; ++level) {
    pyramid.scale_factors.push_back(scale);
    pyramid.level_sigma2.push_back(scale * scale);
    scale *= scale_factor;
  }
  return pyramid;
}

void ScalePyramid::Check() const {
  if (scale_factors.empty()) throw Error("ScalePyramid: no levels");
  if (level_sigma2.size() != scale_factors.size()) {
    throw Error("ScalePyramid: scale_factors and level_sigma2 differ in size");
  }
  if (scale_factors[0] != 1.0) throw Error("ScalePyramid: level 0 scale must be 1");
  for (size_t level = 1; level < scale_factors.size(); ++level) {
    if (!(scale_factors[level] > scale_factors[level - 1])) {
      throw Error("ScalePyramid: scale factors must increase with the level");
    }
  }
  for (double sigma2 : level_sigma2) {
    if (!(sigma2 > 0)) throw Error("ScalePyramid: level_sigma2 must be positive");
  }
}

void FrameOptions::Check() const {
  if (grid_cols < 1 || grid_rows < 1) throw Error("FrameOptions: grid_cols and grid_rows must be >= 1");
  if (static_cast<long long>(grid_cols) * grid_rows > kMaxGridCells) {
    throw Error("FrameOptions: a grid of " + std::to_string(grid_cols) + " x " + std::to_string(grid_rows) +
                " cells is more than " + std::to_string(kMaxGridCells));
  }
  if (bound_samples_per_edge < 2) throw Error("FrameOptions: bound_samples_per_edge must be >= 2");
}

FeatureSet::FeatureSet(FrameFeatures features, const PinholeIntrinsics& intrinsics, int width,
                       int height, const FrameOptions& options)
    : keypoints_(std::move(features.keypoints)),
      descriptors_(std::move(features.descriptors)),
      pyramid_(std::move(features.pyramid)),
      intrinsics_(intrinsics) {
  if (width <= 0 || height <= 0) throw Error("FeatureSet: image size must be positive");
  undistorted_ = keypoints_;
  bounds_ = {0.0, static_cast<double>(width), 0.0, static_cast<double>(height)};
  Initialize(options);
}

FeatureSet::FeatureSet(FrameFeatures features, const CameraModel& lens,
                       const FrameOptions& options)
    : keypoints_(std::move(features.keypoints)),
      descriptors_(std::move(features.descriptors)),
      pyramid_(std::move(features.pyramid)),
      intrinsics_(lens.Intrinsics()) {
  if (lens.width <= 0 || lens.height <= 0) throw Error("FeatureSet: lens image size must be positive");
  options.Check();
  auto undistort = [&](double x, double y) { return intrinsics_.Project(lens.Unproject(Vec2(x, y))); };
  undistorted_ = keypoints_;
  for (cv::KeyPoint& kp : undistorted_) {
    const Vec2 px = undistort(kp.pt.x, kp.pt.y);
    kp.pt = cv::Point2f(static_cast<float>(px.x()), static_cast<float>(px.y()));
  }
  // Bounds: the box around the undistorted image border.
  const double w = lens.width, h = lens.height;
  bounds_ = {std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
             std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest()};
  const int n = options.bound_samples_per_edge;
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    for (const Vec2& border : {Vec2(s * w, 0), Vec2(s * w, h), Vec2(0, s * h), Vec2(w, s * h)}) {
      const Vec2 px = undistort(border.x(), border.y());
      bounds_.min_x = std::min(bounds_.min_x, px.x());
      bounds_.max_x = std::max(bounds_.max_x, px.x());
      bounds_.min_y = std::min(bounds_.min_y, px.y());
      bounds_.max_y = std::max(bounds_.max_y, px.y());
    }
  }
  Initialize(options);
}

FeatureSet::FeatureSet(FeatureSetData data)
    : keypoints_(std::move(data.keypoints)),
      undistorted_(std::move(data.undistorted_keypoints)),
      descriptors_(std::move(data.descriptors)),
      pyramid_(std::move(data.pyramid)),
      intrinsics_(data.intrinsics),
      bounds_(data.bounds) {
  if (undistorted_.size() != keypoints_.size()) {
    throw Error("FeatureSet: " + std::to_string(keypoints_.size()) + " keypoints but " +
                std::to_string(undistorted_.size()) + " undistorted keypoints");
  }
  for (size_t i = 0; i < keypoints_.size(); ++i) {
    if (undistorted_[i].octave != keypoints_[i].octave) {
      throw Error("FeatureSet: keypoint " + std::to_string(i) + " has octave " +
                  std::to_string(keypoints_[i].octave) + " but its undistorted copy " +
                  std::to_string(undistorted_[i].octave));
    }
  }
  // Written as !(a < b) so that NaN bounds fail too.
  if (!(bounds_.min_x < bounds_.max_x) || !(bounds_.min_y < bounds_.max_y) || !std::isfinite(bounds_.min_x) ||
      !std::isfinite(bounds_.max_x) || !std::isfinite(bounds_.min_y) || !std::isfinite(bounds_.max_y)) {
    throw Error("FeatureSet: image bounds must be finite with min < max");
  }
  if (!(intrinsics_.fx > 0) || !(intrinsics_.fy > 0) || !std::isfinite(intrinsics_.fx) ||
      !std::isfinite(intrinsics_.fy) || !std::isfinite(intrinsics_.cx) || !std::isfinite(intrinsics_.cy)) {
    throw Error("FeatureSet: intrinsics must be finite with fx, fy > 0");
  }
  FrameOptions options;
  options.grid_cols = data.grid_cols;
  options.grid_rows = data.grid_rows;
  Initialize(options);
}

FeatureSetData FeatureSet::Data() const {
  FeatureSetData data;
  data.keypoints = keypoints_;
  data.undistorted_keypoints = undistorted_;
  data.descriptors = descriptors_.clone();
  data.pyramid = pyramid_;
  data.intrinsics = intrinsics_;
  data.bounds = bounds_;
  data.grid_cols = grid_cols_;
  data.grid_rows = grid_rows_;
  return data;
}

void FeatureSet::Initialize(const FrameOptions& options) {
  options.Check();
  pyramid_.Check();
  const size_t n = keypoints_.size();
  if (n > 0 && (descriptors_.type() != CV_8U || descriptors_.cols != kDescriptorBytes ||
                static_cast<size_t>(descriptors_.rows) != n)) {
    throw Error("FeatureSet: descriptors must be an N x 32 CV_8U Mat with one row per keypoint (got " +
                std::to_string(descriptors_.rows) + " x " + std::to_string(descriptors_.cols) +
                " for " + std::to_string(n) + " keypoints)");
  }
  for (const cv::KeyPoint& kp : keypoints_) {
    if (kp.octave < 0 || kp.octave >= pyramid_.NumLevels()) {
      throw Error("FeatureSet: keypoint octave " + std::to_string(kp.octave) + " outside the pyramid");
    }
  }
  grid_cols_ = options.grid_cols;
  grid_rows_ = options.grid_rows;
  cell_width_ = (bounds_.max_x - bounds_.min_x) / grid_cols_;
  cell_height_ = (bounds_.max_y - bounds_.min_y) / grid_rows_;
  grid_.assign(static_cast<size_t>(grid_cols_ * grid_rows_), {});
  for (size_t i = 0; i < n; ++i) {
    const cv::Point2f& pt = undistorted_[i].pt;
    // Keypoints that undistort outside the bounds are kept but never found by area.
    if (!bounds_.Contains(pt.x, pt.y)) continue;
    const int col = std::min(grid_cols_ - 1, static_cast<int>((pt.x - bounds_.min_x) / cell_width_));
    const int row = std::min(grid_rows_ - 1, static_cast<int>((pt.y - bounds_.min_y) / cell_height_));
    grid_[CellIndex(col, row)].push_back(i);
  }
}

std::vector<size_t> FeatureSet::GetFeaturesInArea(double x, double y, double radius,
                                                  int min_level, int max_level) const {
  std::vector<size_t> indices;
  if (!(radius >= 0)) return indices;
  const int col0 = std::max(0, static_cast<int>(std::floor((x - radius - bounds_.min_x) / cell_width_)));
  const int col1 = std::min(grid_cols_ - 1,
                            static_cast<int>(std::floor((x + radius - bounds_.min_x) / cell_width_)));
  const int row0 = std::max(0, static_cast<int>(std::floor((y - radius - bounds_.min_y) / cell_height_)));
  const int row1 = std::min(grid_rows_ - 1,
                            static_cast<int>(std::floor((y + radius - bounds_.min_y) / cell_height_)));
  const double radius2 = radius * radius;
  for (int row = row0; row <= row1; ++row) {
    for (int col = col0; col <= col1; ++col) {
      for (size_t i : grid_[CellIndex(col, row)]) {
        const cv::KeyPoint& kp = undistorted_[i];
        if (kp.octave < min_level || kp.octave > max_level) continue;
        const double dx = kp.pt.x - x, dy = kp.pt.y - y;
        if (dx * dx + dy * dy <= radius2) indices.push_back(i);
      }
    }
  }
  std::sort(indices.begin(), indices.end());
  return indices;
}

}  // namespace fwslam
