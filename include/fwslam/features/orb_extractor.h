#pragma once
// ORB feature extraction: oriented FAST keypoints spread evenly over an image
// pyramid, with 256-bit rotated-BRIEF descriptors computed by OpenCV's ORB code
// (so they are compatible with a vocabulary trained on cv::ORB descriptors).

#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "fwslam/features/orb_extractor_config.h"

namespace fwslam {

/// Extracts ORB features the ORB-SLAM way:
///  - pyramid of num_levels images, level l scaled by 1/scale_factor^l
///    (bilinear, each level from the previous one, as cv::ORB builds it);
///  - FAST corners per ~30 px grid cell with initial_fast_threshold, falling back
///    to min_fast_threshold in cells where the first finds nothing;
///  - per-level budgets proportional to the level's area (a geometric series in
///    1/scale_factor^2), spread over the level by a quadtree that keeps the
///    strongest FAST response per node;
///  - orientation from the intensity centroid of a circular patch;
///  - rotated-BRIEF descriptors from cv::ORB::compute on the level image.
///
/// Output keypoints are in level-0 pixels, sorted by level: octave = level,
/// size = patch size * level scale, angle in degrees [0, 360), response = FAST
/// score. Row i of the descriptor Mat belongs to keypoint i. The result is a
/// deterministic function of the image and mask. Not thread-safe: it keeps
/// scratch buffers between calls; use one extractor per thread.
class ORBextractor {
 public:
  /// Side of the patch the descriptor and orientation are computed on, pixels
  /// at the keypoint's level (the size cv::ORB's test pattern was learnt for).
  static constexpr int kPatchSize = 31;
  /// Radius of the circular patch of the intensity centroid, level pixels.
  static constexpr int kHalfPatchSize = 15;
  /// Keypoints keep this distance (level pixels) from the image border and from
  /// masked pixels: the rotated BRIEF pattern reaches ~18.4 px from the centre,
  /// so every test pair lies on real, valid pixels and cv::ORB::compute (with
  /// the same edge threshold) drops no keypoint.
  static constexpr int kEdgeThreshold = 19;
  /// Side of the cells in which the FAST threshold adapts, level pixels.
  static constexpr int kCellSize = 30;
  /// Side of the blocks, level pixels, whose whole neighbourhood is tested
  /// against the mask once, so corners in clear blocks skip their own test.
  static constexpr int kMaskBlock = 16;
  /// Step, level-0 pixels, of the coarse copy of the mask's integral that
  /// answers "no masked pixel here" without touching the full-resolution one.
  static constexpr int kCoarseMaskStep = 8;

  explicit ORBextractor(const ORBextractorConfig& config);

  /// Extracts keypoints and descriptors from a CV_8UC1 image. `mask` is empty or
  /// CV_8UC1 of the image's size; no keypoint (nor any pixel of its descriptor
  /// patch) lies where mask == 0, at any level. Throws Error on bad inputs.
  void Extract(const cv::Mat& image, const cv::Mat& mask, std::vector<cv::KeyPoint>* keypoints,
               cv::Mat* descriptors);

  const ORBextractorConfig& Config() const { return config_; }
  int NumLevels() const { return config_.num_levels; }
  float ScaleFactor() const { return static_cast<float>(config_.scale_factor); }
  /// scale_factor^l per level l (level-0 pixels per level-l pixel).
  const std::vector<float>& ScaleFactors() const { return scale_factors_; }
  const std::vector<float>& InverseScaleFactors() const { return inverse_scale_factors_; }
  /// Variance of a keypoint position at level l relative to level 0: scale^2.
  const std::vector<float>& LevelSigma2() const { return level_sigma2_; }
  const std::vector<float>& InverseLevelSigma2() const { return inverse_level_sigma2_; }
  /// Keypoint budget of each level (sums to num_features).
  const std::vector<int>& FeaturesPerLevel() const { return features_per_level_; }
  /// The pyramid of the last Extract() call (level 0 shares the input image).
  const std::vector<cv::Mat>& ImagePyramid() const { return pyramid_; }

 private:
  struct LevelScratch {
    std::vector<cv::KeyPoint> corners;      // FAST candidates, level pixels.
    std::vector<cv::KeyPoint> cell_corners;  // Reused per-cell FAST output.
    std::vector<int> cell_counts;
    // Per kMaskBlock-square of the level: 0 not yet known, 1 no keypoint in it
    // can touch the mask, 2 keypoints in it need their own test.
    std::vector<uint8_t> mask_blocks;
    int mask_block_cols = 0;
    std::vector<cv::KeyPoint> kept;         // After distribution, level pixels.
    cv::Mat descriptors;
  };

  /// Levels 1.. of the pyramid (level 0 is the image itself).
  void BuildPyramid(const cv::Mat& image);
  /// Quadtree selection of `budget` of the level's corners into its `kept`.
  void Distribute(int level, int budget);
  void BuildInvalidIntegral(const cv::Mat& mask);
  /// True when the square of half-side kEdgeThreshold (level pixels) around
  /// the integer corner (x, y) at `level` touches a masked level-0 pixel.
  /// Decided per block of corners where the block's neighbourhood is clear.
  bool CornerTouchesMask(int level, int x, int y);
  /// Masked level-0 pixels under a box given in level pixels; `area` (may be
  /// null) receives the number of level-0 pixels examined.
  long CountInvalid(int level, const cv::Rect2f& box, long* area) const;
  void DetectCorners(int level);
  void ComputeOrientationAndDescriptors(int level);

  ORBextractorConfig config_;
  std::vector<float> scale_factors_, inverse_scale_factors_;
  std::vector<float> level_sigma2_, inverse_level_sigma2_;
  std::vector<int> features_per_level_;
  std::vector<int> circle_half_width_;  // Per row offset v: max |u| in the centroid patch.
  std::vector<cv::Ptr<cv::ORB>> descriptor_computers_;  // One per level (concurrent use).

  std::vector<cv::Mat> pyramid_;
  cv::Mat invalid_integral_;  // CV_32S integral of (mask == 0); empty without a mask.
  cv::Mat coarse_invalid_integral_;  // invalid_integral_ at every kCoarseMaskStep-th row and column (and the last).
  std::vector<LevelScratch> scratch_;
};

}  // namespace fwslam
