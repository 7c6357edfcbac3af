#include "fwslam/features/orb_extractor.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/features/descriptor.h"
#include "fwslam/features/keypoint_distribution.h"

namespace fwslam {
namespace {

// FAST-9 tests a Bresenham circle of this radius: a corner needs that many
// valid pixels around it, so FAST runs on regions padded by it.
constexpr int kFastRadius = 3;

// Intensity-centroid orientation (Rosin): the angle of the vector from the
// patch centre to its intensity centroid, m01 / m10 over a disc, in degrees.
float IntensityCentroidAngle(const cv::Mat& image, int x, int y, const std::vector<int>& half_width) {
  const int radius = static_cast<int>(half_width.size()) - 1;
  long m10 = 0, m01 = 0;
  const uint8_t* centre = image.ptr<uint8_t>(y) + x;
  const int step = static_cast<int>(image.step1());
  for (int u = -radius; u <= radius; ++u) m10 += u * centre[u];
  for (int v = 1; v <= radius; ++v) {
    const uint8_t* below = centre + v * step;
    const uint8_t* above = centre - v * step;
    long row_sum_difference = 0;
    for (int u = -half_width[static_cast<size_t>(v)]; u <= half_width[static_cast<size_t>(v)]; ++u) {
      m10 += u * (below[u] + above[u]);
      row_sum_difference += below[u] - above[u];
    }
    m01 += v * row_sum_difference;
  }
  float angle = static_cast<float>(std::atan2(static_cast<double>(m01), static_cast<double>(m10)) *
                                   180.0 / CV_PI);
  if (angle < 0.f) angle += 360.f;
  if (angle >= 360.f) angle -= 360.f;
  return angle;
}

}  // namespace

ORBextractor::ORBextractor(const ORBextractorConfig& config) : config_(config) {
  config_.Check();
  const int levels = config_.num_levels;
  scale_factors_.resize(static_cast<size_t>(levels));
  inverse_scale_factors_.resize(scale_factors_.size());
  level_sigma2_.resize(scale_factors_.size());
  inverse_level_sigma2_.resize(scale_factors_.size());
  for (int l = 0; l < levels; ++l) {
    // Computed like cv::ORB's level scale (float of a double power) so the
    // pyramids agree pixel for pixel.
    const float scale = static_cast<float>(std::pow(config_.scale_factor, static_cast<double>(l)));
    const size_t i = static_cast<size_t>(l);
    scale_factors_[i] = scale;
    inverse_scale_factors_[i] = 1.f / scale;
    level_sigma2_[i] = scale * scale;
    inverse_level_sigma2_[i] = 1.f / (scale * scale);
  }

  // Budgets proportional to level area: n_l = n_0 r^l with r = 1/s^2, sum = N.
  const double ratio = 1.0 / (config_.scale_factor * config_.scale_factor);
  const double first = config_.num_features * (1.0 - ratio) / (1.0 - std::pow(ratio, levels));
  features_per_level_.assign(static_cast<size_t>(levels), 0);
  int assigned = 0;
  for (int l = 0; l + 1 < levels; ++l) {
    const int n = static_cast<int>(std::lround(first * std::pow(ratio, l)));
    features_per_level_[static_cast<size_t>(l)] = std::min(n, config_.num_features - assigned);
    assigned += features_per_level_[static_cast<size_t>(l)];
  }
  features_per_level_.back() = config_.num_features - assigned;

  // The disc u^2 + v^2 <= r^2 + r (radius ~r + 1/2): defined by u^2 + v^2 it is
  // symmetric under 90-degree rotations, so orientations rotate exactly with the image.
  circle_half_width_.resize(kHalfPatchSize + 1);
  const int disc_bound = kHalfPatchSize * kHalfPatchSize + kHalfPatchSize;
  for (int v = 0; v <= kHalfPatchSize; ++v) {
    int u = 0;
    while ((u + 1) * (u + 1) + v * v <= disc_bound) ++u;
    circle_half_width_[static_cast<size_t>(v)] = u;
  }

  for (int l = 0; l < levels; ++l) {
    // A single-level cv::ORB run on our own level image: its edge threshold
    // equals ours so it keeps every keypoint, in order.
    descriptor_computers_.push_back(cv::ORB::create(config_.num_features, 1.2f, 1, kEdgeThreshold, 0, 2,
                                                    cv::ORB::HARRIS_SCORE, kPatchSize,
                                                    config_.initial_fast_threshold));
  }
  scratch_.resize(static_cast<size_t>(levels));
}

void ORBextractor::BuildPyramid(const cv::Mat& image) {
  // pyramid_ is sized and pyramid_[0] set by the caller: level 0 is read
  // concurrently while this runs.
  for (size_t l = 1; l < pyramid_.size(); ++l) {
    const float scale = scale_factors_[l];
    const cv::Size size(cvRound(image.cols / scale), cvRound(image.rows / scale));
    // Each level from the previous with exact bilinear interpolation: what
    // cv::ORB does, so descriptors match cv::ORB's for the same keypoints.
    cv::resize(pyramid_[l - 1], pyramid_[l], size, 0, 0, cv::INTER_LINEAR_EXACT);
  }
}

void ORBextractor::Distribute(int level, int budget) {
  LevelScratch& scratch = scratch_[static_cast<size_t>(level)];
  const cv::Mat& image = pyramid_[static_cast<size_t>(level)];
  const cv::Rect2f region(static_cast<float>(kEdgeThreshold), static_cast<float>(kEdgeThreshold),
                          static_cast<float>(image.cols - 2 * kEdgeThreshold),
                          static_cast<float>(image.rows - 2 * kEdgeThreshold));
  scratch.kept.clear();
  if (region.width <= 0 || region.height <= 0) return;
  for (int index : DistributeQuadtree(scratch.corners, region, budget)) {
    scratch.kept.push_back(scratch.corners[static_cast<size_t>(index)]);
  }
}

void ORBextractor::BuildInvalidIntegral(const cv::Mat& mask) {
  if (mask.empty()) {
    invalid_integral_.release();
    coarse_invalid_integral_.release();
    return;
  }
  cv::Mat invalid;
  cv::compare(mask, 0, invalid, cv::CMP_EQ);
  invalid /= 255;
  cv::integral(invalid, invalid_integral_, CV_32S);
  // The integral sampled every kCoarseMaskStep pixels (and at the last row and
  // column): small enough to stay in cache, where the full one (8 MB at 1080p)
  // costs a cache miss per corner looked up.
  const int cols = invalid_integral_.cols - 1, rows = invalid_integral_.rows - 1;
  const int coarse_cols = (cols + kCoarseMaskStep - 1) / kCoarseMaskStep + 1;
  const int coarse_rows = (rows + kCoarseMaskStep - 1) / kCoarseMaskStep + 1;
  coarse_invalid_integral_.create(coarse_rows, coarse_cols, CV_32S);
  for (int j = 0; j < coarse_rows; ++j) {
    const int* source = invalid_integral_.ptr<int>(std::min(j * kCoarseMaskStep, rows));
    int* target = coarse_invalid_integral_.ptr<int>(j);
    for (int i = 0; i < coarse_cols; ++i) target[i] = source[std::min(i * kCoarseMaskStep, cols)];
  }
}

bool ORBextractor::CornerTouchesMask(int level, int x, int y) {
  if (invalid_integral_.empty()) return false;
  LevelScratch& scratch = scratch_[static_cast<size_t>(level)];
  const auto box_around = [](int x0, int y0, int side) {
    // The squares of half-side kEdgeThreshold around the pixels [x0, x0 + side) x [y0, y0 + side).
    return cv::Rect2f(static_cast<float>(x0 - kEdgeThreshold), static_cast<float>(y0 - kEdgeThreshold),
                      static_cast<float>(side - 1 + 2 * kEdgeThreshold),
                      static_cast<float>(side - 1 + 2 * kEdgeThreshold));
  };
  uint8_t& block =
      scratch.mask_blocks[static_cast<size_t>((y / kMaskBlock) * scratch.mask_block_cols + x / kMaskBlock)];
  if (block == 0) {
    // CountInvalid grows with the box, so a clear block's corners are all clear.
    block = CountInvalid(level, box_around(x - x % kMaskBlock, y - y % kMaskBlock, kMaskBlock), nullptr) == 0 ? 1 : 2;
  }
  if (block == 1) return false;
  return CountInvalid(level, box_around(x, y, 1), nullptr) > 0;
}

long ORBextractor::CountInvalid(int level, const cv::Rect2f& box, long* area) const {
  // The level box covers the level-0 pixels from floor(start * s) to ceil(end * s).
  const float scale = scale_factors_[static_cast<size_t>(level)];
  const int cols = invalid_integral_.cols - 1, rows = invalid_integral_.rows - 1;
  const int x0 = std::clamp(static_cast<int>(std::floor(box.x * scale)), 0, cols);
  const int y0 = std::clamp(static_cast<int>(std::floor(box.y * scale)), 0, rows);
  const int x1 = std::clamp(static_cast<int>(std::ceil((box.x + box.width) * scale)) + 1, 0, cols);
  const int y1 = std::clamp(static_cast<int>(std::ceil((box.y + box.height) * scale)) + 1, 0, rows);
  if (area != nullptr) *area = static_cast<long>(std::max(0, x1 - x0)) * std::max(0, y1 - y0);
  if (x0 >= x1 || y0 >= y1) return 0;
  // The enclosing box on the coarse grid holds at least as many invalid
  // pixels: none there (the common case, away from the mask) means none here.
  const int cx0 = x0 / kCoarseMaskStep, cy0 = y0 / kCoarseMaskStep;
  const int cx1 = (x1 + kCoarseMaskStep - 1) / kCoarseMaskStep, cy1 = (y1 + kCoarseMaskStep - 1) / kCoarseMaskStep;
  const cv::Mat& coarse = coarse_invalid_integral_;
  if (coarse.at<int>(cy1, cx1) - coarse.at<int>(cy0, cx1) - coarse.at<int>(cy1, cx0) + coarse.at<int>(cy0, cx0) == 0) {
    return 0;
  }
  return static_cast<long>(invalid_integral_.at<int>(y1, x1)) - invalid_integral_.at<int>(y0, x1) -
         invalid_integral_.at<int>(y1, x0) + invalid_integral_.at<int>(y0, x0);
}

void ORBextractor::DetectCorners(int level) {
  LevelScratch& scratch = scratch_[static_cast<size_t>(level)];
  scratch.kept.clear();
  const cv::Mat& image = pyramid_[static_cast<size_t>(level)];
  // Keypoints lie in [kEdgeThreshold, size - kEdgeThreshold); FAST needs its
  // circle around each, so it runs on that region padded by the FAST radius.
  const int x_min = kEdgeThreshold, y_min = kEdgeThreshold;
  const int x_end = image.cols - kEdgeThreshold, y_end = image.rows - kEdgeThreshold;
  scratch.corners.clear();
  if (x_end - x_min < 1 || y_end - y_min < 1) return;
  if (!invalid_integral_.empty()) {
    scratch.mask_block_cols = (image.cols + kMaskBlock - 1) / kMaskBlock;
    scratch.mask_blocks.assign(
        static_cast<size_t>(scratch.mask_block_cols * ((image.rows + kMaskBlock - 1) / kMaskBlock)), 0);
  }
  const cv::Rect detect_area(x_min - kFastRadius, y_min - kFastRadius, x_end - x_min + 2 * kFastRadius,
                             y_end - y_min + 2 * kFastRadius);

  // One FAST pass over the level at the initial threshold (a cell-by-cell pass
  // would give the same corners up to non-maximum suppression at cell borders).
  cv::FAST(image(detect_area), scratch.cell_corners, config_.initial_fast_threshold, true);
  const int cells_x = std::max(1, (x_end - x_min) / kCellSize);
  const int cells_y = std::max(1, (y_end - y_min) / kCellSize);
  const float cell_w = static_cast<float>(x_end - x_min) / cells_x;
  const float cell_h = static_cast<float>(y_end - y_min) / cells_y;
  scratch.cell_counts.assign(static_cast<size_t>(cells_x * cells_y), 0);
  auto cell_of = [&](float x, float y) {
    const int cx = std::min(cells_x - 1, static_cast<int>((x - x_min) / cell_w));
    const int cy = std::min(cells_y - 1, static_cast<int>((y - y_min) / cell_h));
    return cy * cells_x + cx;
  };
  for (cv::KeyPoint corner : scratch.cell_corners) {
    corner.pt.x += detect_area.x;
    corner.pt.y += detect_area.y;
    if (corner.pt.x < x_min || corner.pt.x >= x_end || corner.pt.y < y_min || corner.pt.y >= y_end) continue;
    if (CornerTouchesMask(level, static_cast<int>(corner.pt.x), static_cast<int>(corner.pt.y))) continue;
    ++scratch.cell_counts[static_cast<size_t>(cell_of(corner.pt.x, corner.pt.y))];
    scratch.corners.push_back(corner);
  }

  // Low-contrast cells retry at the minimum threshold.
  // Consecutive retried cells of a row share one FAST call: a call costs a few
  // microseconds before it sees a pixel, more than a 30 px cell's pixels do.
  // Inside a run, non-maximum suppression then also sees across cell borders,
  // as in the first pass.
  auto cell_x = [&](int cx) { return cx == cells_x ? x_end : x_min + static_cast<int>(std::ceil(cx * cell_w)); };
  auto retry_run = [&](int run_x0, int run_x1, int cell_y0, int cell_y1) {
    const cv::Rect roi(run_x0 - kFastRadius, cell_y0 - kFastRadius, run_x1 - run_x0 + 2 * kFastRadius,
                       cell_y1 - cell_y0 + 2 * kFastRadius);
    cv::FAST(image(roi), scratch.cell_corners, config_.min_fast_threshold, true);
    for (cv::KeyPoint corner : scratch.cell_corners) {
      corner.pt.x += roi.x;
      corner.pt.y += roi.y;
      if (corner.pt.x < run_x0 || corner.pt.x >= run_x1 || corner.pt.y < cell_y0 || corner.pt.y >= cell_y1) continue;
      if (CornerTouchesMask(level, static_cast<int>(corner.pt.x), static_cast<int>(corner.pt.y))) continue;
      scratch.corners.push_back(corner);
    }
  };
  for (int cy = 0; cy < cells_y; ++cy) {
    const int cell_y0 = y_min + static_cast<int>(std::ceil(cy * cell_h));
    const int cell_y1 = cy + 1 == cells_y ? y_end : y_min + static_cast<int>(std::ceil((cy + 1) * cell_h));
    if (cell_y1 <= cell_y0) continue;
    int run_start = -1;  // First cell of the current run of cells to retry.
    for (int cx = 0; cx <= cells_x; ++cx) {
      bool retry = false;
      if (cx < cells_x && scratch.cell_counts[static_cast<size_t>(cy * cells_x + cx)] == 0 &&
          cell_x(cx + 1) > cell_x(cx)) {
        retry = true;
        // A cell wholly inside the masked area cannot hold a keypoint.
        if (!invalid_integral_.empty()) {
          const cv::Rect2f box(static_cast<float>(cell_x(cx)), static_cast<float>(cell_y0),
                               static_cast<float>(cell_x(cx + 1) - cell_x(cx) - 1),
                               static_cast<float>(cell_y1 - cell_y0 - 1));
          long area = 0;
          retry = CountInvalid(level, box, &area) < area;
        }
      }
      if (retry && run_start < 0) run_start = cx;
      if (!retry && run_start >= 0) {
        retry_run(cell_x(run_start), cell_x(cx), cell_y0, cell_y1);
        run_start = -1;
      }
    }
  }
}

void ORBextractor::ComputeOrientationAndDescriptors(int level) {
  LevelScratch& scratch = scratch_[static_cast<size_t>(level)];
  const cv::Mat& image = pyramid_[static_cast<size_t>(level)];
  for (cv::KeyPoint& keypoint : scratch.kept) {
    keypoint.angle = IntensityCentroidAngle(image, static_cast<int>(keypoint.pt.x),
                                            static_cast<int>(keypoint.pt.y), circle_half_width_);
    keypoint.size = static_cast<float>(kPatchSize);
    keypoint.octave = 0;
  }
  if (scratch.kept.empty()) {
    scratch.descriptors.release();
    return;
  }
  const size_t count = scratch.kept.size();
  descriptor_computers_[static_cast<size_t>(level)]->compute(image, scratch.kept, scratch.descriptors);
  if (scratch.kept.size() != count || scratch.descriptors.rows != static_cast<int>(count)) {
    throw Error("ORBextractor: cv::ORB::compute dropped keypoints at level " + std::to_string(level));
  }
}

void ORBextractor::Extract(const cv::Mat& image, const cv::Mat& mask, std::vector<cv::KeyPoint>* keypoints,
                           cv::Mat* descriptors) {
  if (keypoints == nullptr || descriptors == nullptr) throw Error("ORBextractor: null output");
  if (image.empty() || image.type() != CV_8UC1) throw Error("ORBextractor: image must be a non-empty CV_8UC1");
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != image.size()))
    throw Error("ORBextractor: mask must be CV_8UC1 of the image's size");

  BuildInvalidIntegral(mask);
  const int levels = NumLevels();
  auto detect = [&](int l) {
    DetectCorners(l);
    Distribute(l, features_per_level_[static_cast<size_t>(l)]);
  };
  // Level 0 needs no resizing: detect on it while the rest of the pyramid is built.
  pyramid_.resize(scale_factors_.size());
  pyramid_[0] = image;
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& range) {
    for (int task = range.start; task < range.end; ++task) {
      if (task == 0) detect(0); else BuildPyramid(image);
    }
  });
  cv::parallel_for_(cv::Range(1, levels), [&](const cv::Range& range) {
    for (int l = range.start; l < range.end; ++l) detect(l);
  });

  // A level that cannot fill its budget hands the rest to the next (coarser)
  // one, so the total stays close to num_features; sequential, and only when a
  // level falls short.
  int carry = 0;
  for (int l = 0; l < levels; ++l) {
    const int budget = features_per_level_[static_cast<size_t>(l)] + carry;
    if (carry > 0) Distribute(l, budget);
    carry = budget - static_cast<int>(scratch_[static_cast<size_t>(l)].kept.size());
  }

  cv::parallel_for_(cv::Range(0, levels), [&](const cv::Range& range) {
    for (int l = range.start; l < range.end; ++l) ComputeOrientationAndDescriptors(l);
  });

  size_t total = 0;
  for (const LevelScratch& scratch : scratch_) total += scratch.kept.size();
  keypoints->clear();
  keypoints->reserve(total);
  descriptors->create(static_cast<int>(total), kDescriptorBytes, CV_8U);
  int row = 0;
  for (int l = 0; l < levels; ++l) {
    const LevelScratch& scratch = scratch_[static_cast<size_t>(l)];
    const float scale = scale_factors_[static_cast<size_t>(l)];
    for (size_t k = 0; k < scratch.kept.size(); ++k) {
      cv::KeyPoint keypoint = scratch.kept[k];
      keypoint.pt *= scale;
      keypoint.size = kPatchSize * scale;
      keypoint.octave = l;
      keypoints->push_back(keypoint);
      scratch.descriptors.row(static_cast<int>(k)).copyTo(descriptors->row(row++));
    }
  }
}

}  // namespace fwslam
