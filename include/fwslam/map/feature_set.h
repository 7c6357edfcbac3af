#pragma once
// FeatureSet: the immutable features of one image (keypoints, undistorted
// positions, descriptors, pyramid scales, camera, bounds and a search grid).
// Built once by Frame; a KeyFrame made from that Frame shares the same object
// (std::shared_ptr<const FeatureSet>), so the features are never copied and,
// being immutable, need no mutex. A loaded map rebuilds it from its stored
// fields (FeatureSetData).
//
// Built from what the ORB extractor outputs: keypoints in level-0 pixels of the
// image the extractor saw (octave = pyramid level, angle in degrees), an N x 32
// CV_8U descriptor Mat and the pyramid's scales. Two camera paths:
//  - stabilized: the image is already an undistorted pinhole (virtual) image,
//    keypoints are used as they are;
//  - raw: keypoints are undistorted through the lens model (CameraModel::Unproject)
//    and re-projected with the lens's pinhole part.
// Everything downstream (grid, matching, poses) works in undistorted pixels.

#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_model.h"

namespace fwslam {

/// Per-level scale of an image pyramid: scale_factors[l] = scale_factor^l and
/// level_sigma2[l] = scale_factors[l]^2 (variance, in level-0 pixels^2, of a
/// keypoint detected at level l when the level-0 variance is 1).
struct ScalePyramid {
  std::vector<double> scale_factors;
  std::vector<double> level_sigma2;

  /// The pyramid of an extractor with `num_levels` levels of ratio `scale_factor`.
  static ScalePyramid Make(int num_levels, double scale_factor);
  int NumLevels() const { return static_cast<int>(scale_factors.size()); }
  /// Ratio between consecutive levels (1 for a single-level pyramid).
  double ScaleFactor() const { return NumLevels() > 1 ? scale_factors[1] : 1.0; }
  double InvSigma2(int level) const { return 1.0 / level_sigma2[static_cast<size_t>(level)]; }
  /// Throws Error unless non-empty, equally sized, level 0 = 1 and increasing.
  void Check() const;
};

/// Axis-aligned bounds of the undistorted image, pixels (max exclusive).
struct ImageBounds {
  double min_x = 0, max_x = 0, min_y = 0, max_y = 0;
  bool Contains(double x, double y) const { return x >= min_x && x < max_x && y >= min_y && y < max_y; }
};

struct FrameOptions {
  int grid_cols = 64;  ///< Cells across the image of the keypoint grid (ORB-SLAM's FRAME_GRID_COLS).
  int grid_rows = 48;  ///< Cells down the image (FRAME_GRID_ROWS).
  /// Raw path: border samples per image edge undistorted to find the bounds
  /// (corners alone miss the bulge of barrel distortion).
  int bound_samples_per_edge = 16;
  /// Most cells of the grid (each an index list, also when empty): four times
  /// the default's, a cap that keeps a stored grid size (atlas file) from
  /// costing more memory than the keypoints it indexes.
  static constexpr int kMaxGridCells = 4 * 64 * 48;
  void Check() const;
};

/// What the extractor produced for one image.
struct FrameFeatures {
  std::vector<cv::KeyPoint> keypoints;  ///< Level-0 pixels, octave = level, angle in degrees.
  cv::Mat descriptors;                  ///< N x 32 CV_8U, row i for keypoint i.
  ScalePyramid pyramid;
};

/// What a FeatureSet stores that cannot be derived (the search grid is
/// rebuilt from it); FeatureSet::Data() gives it back, so a map can be saved
/// and loaded without the lens model or the image.
struct FeatureSetData {
  std::vector<cv::KeyPoint> keypoints;              ///< As extracted (distorted pixels in the raw path).
  std::vector<cv::KeyPoint> undistorted_keypoints;  ///< The same keypoints at undistorted positions.
  cv::Mat descriptors;                              ///< N x 32 CV_8U.
  ScalePyramid pyramid;
  PinholeIntrinsics intrinsics;
  ImageBounds bounds;
  int grid_cols = 0;  ///< FrameOptions::grid_cols the set was built with.
  int grid_rows = 0;  ///< FrameOptions::grid_rows.
};

class FeatureSet {
 public:
  /// "Any level" upper bound for GetFeaturesInArea.
  static constexpr int kAnyLevel = std::numeric_limits<int>::max();

  /// Stabilized path: keypoints already in the undistorted pinhole image
  /// `intrinsics` of width x height pixels.
  FeatureSet(FrameFeatures features, const PinholeIntrinsics& intrinsics, int width, int height,
             const FrameOptions& options = {});
  /// Raw path: keypoints in the distorted image of `lens` (lens.width x lens.height),
  /// undistorted into the pinhole lens.Intrinsics().
  FeatureSet(FrameFeatures features, const CameraModel& lens, const FrameOptions& options = {});
  /// From stored fields; throws Error naming what is inconsistent (sizes,
  /// octaves, bounds, intrinsics, grid).
  explicit FeatureSet(FeatureSetData data);
  /// The stored fields (descriptors cloned: this set stays immutable).
  FeatureSetData Data() const;

  size_t NumFeatures() const { return keypoints_.size(); }
  /// As the extractor returned them (distorted pixels in the raw path).
  const std::vector<cv::KeyPoint>& Keypoints() const { return keypoints_; }
  /// Same keypoints with undistorted pixel positions; use these for geometry.
  const std::vector<cv::KeyPoint>& UndistortedKeypoints() const { return undistorted_; }
  const cv::KeyPoint& UndistortedKeypoint(size_t i) const { return undistorted_[i]; }
  const cv::Mat& Descriptors() const { return descriptors_; }
  const uint8_t* Descriptor(size_t i) const { return descriptors_.ptr<uint8_t>(static_cast<int>(i)); }
  const ScalePyramid& Pyramid() const { return pyramid_; }
  const PinholeIntrinsics& Intrinsics() const { return intrinsics_; }
  const ImageBounds& Bounds() const { return bounds_; }
  bool IsInImage(double x, double y) const { return bounds_.Contains(x, y); }

  /// Indices of keypoints whose undistorted position lies within `radius`
  /// pixels (Euclidean, inclusive) of (x, y) and whose octave is in
  /// [min_level, max_level], in increasing index order.
  std::vector<size_t> GetFeaturesInArea(double x, double y, double radius, int min_level = 0,
                                        int max_level = kAnyLevel) const;

 private:
  void Initialize(const FrameOptions& options);
  size_t CellIndex(int col, int row) const { return static_cast<size_t>(row * grid_cols_ + col); }

  std::vector<cv::KeyPoint> keypoints_;
  std::vector<cv::KeyPoint> undistorted_;
  cv::Mat descriptors_;
  ScalePyramid pyramid_;
  PinholeIntrinsics intrinsics_;
  ImageBounds bounds_;

  int grid_cols_ = 0, grid_rows_ = 0;
  double cell_width_ = 1, cell_height_ = 1;  ///< Pixels per grid cell.
  std::vector<std::vector<size_t>> grid_;    ///< Keypoint indices per cell, row-major.
};

}  // namespace fwslam
