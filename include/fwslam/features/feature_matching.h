#pragma once
// 2D-2D ORB matching on raw keypoints and descriptors (no Frame or MapPoint):
// the window search of monocular initialization and the epipolar-constrained
// search used to triangulate between two views. Projection searches against
// MapPoints live in the matching module.

#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/types.h"

namespace fwslam {

/// A uniform grid over the keypoints of one image for window queries.
class KeypointGrid {
 public:
  /// Default cell side, pixels: a few keypoints per cell at 1000-2000 features.
  static constexpr float kDefaultCellSize = 16.f;

  /// Indexes `keypoints` (level-0 pixels) of an image of `image_size`; points
  /// outside the image go to the border cells. The keypoints must outlive it.
  KeypointGrid(const std::vector<cv::KeyPoint>& keypoints, cv::Size image_size,
               float cell_size_px = kDefaultCellSize);

  /// Indices (ascending) of the keypoints with |x - cx| < radius and |y - cy| < radius
  /// and octave in [min_level, max_level] (max_level < 0: no upper bound).
  void FeaturesInArea(float cx, float cy, float radius, int min_level, int max_level,
                      std::vector<int>* indices) const;

  /// Candidate keypoints for a band of half-width `band_px` around the line
  /// a x + b y + c = 0: those of every cell the band touches (a superset; the
  /// caller tests the exact distance). Clears `indices` first.
  void CellsNearLine(const Vec3& line, float band_px, std::vector<int>* indices) const;

  const std::vector<cv::KeyPoint>& Keypoints() const { return *keypoints_; }

 private:
  const std::vector<cv::KeyPoint>* keypoints_;
  float cell_size_;
  int cols_, rows_;
  /// The keypoints' extent: those outside the image (undistorted ones can be)
  /// sit in the edge cells, which CellsNearLine widens to reach them.
  float min_x_ = 0.f, max_x_ = 0.f, min_y_ = 0.f, max_y_ = 0.f;
  std::vector<std::vector<int>> cells_;  // Row-major, cols_ x rows_.
};

/// Options of SearchForInitialization (ORB-SLAM's defaults for monocular start).
struct InitializationMatchOptions {
  float window_radius_px = 100.f;  ///< Half-side of the square search window, level-0 pixels.
  int min_level = 0;               ///< Pyramid levels searched in both images: [min, max];
  int max_level = 0;               ///< finest only, where positions are most precise.
  int max_distance = 50;           ///< Hamming threshold (bits of 256) for a match.
  float ratio = 0.9f;              ///< Best must be < ratio * second best distance.
  bool check_orientation = true;   ///< Reject matches off the dominant rotation.

  void Check() const;
};

/// Matches keypoints of image 1 to image 2 for initialization: for each
/// keypoint i1 of the searched levels, the candidates of image 2 in a window
/// around (*search_positions)[i1] (initially the keypoints' own positions,
/// then last matched positions); best Hamming distance under the threshold and
/// the ratio test, the best i1 per target kept, orientation consistency.
/// Returns the number of matches; (*matches12)[i1] = i2 or -1. On success the
/// matched entries of *search_positions move to the matched positions.
int SearchForInitialization(const std::vector<cv::KeyPoint>& keypoints1, const cv::Mat& descriptors1,
                            const KeypointGrid& grid2, const cv::Mat& descriptors2,
                            const InitializationMatchOptions& options,
                            std::vector<cv::Point2f>* search_positions, std::vector<int>* matches12);

/// Options of SearchEpipolar.
struct EpipolarMatchOptions {
  int max_distance = 50;            ///< Hamming threshold, bits.
  float ratio = 0.75f;              ///< Best < ratio * second best along the band (ambiguity).
  double epipolar_chi2 = 3.841;     ///< Chi-square 95 %, 1 DOF, on distance^2 / sigma^2.
  /// Keypoints of image 2 closer than this to the epipole (level-0 pixels,
  /// times sqrt(level scale)) are skipped: their rays are nearly parallel.
  double min_epipole_distance_px = 10.0;
  bool check_orientation = true;    ///< Reject matches off the dominant rotation.

  void Check() const;
};

/// Matches keypoints of two views under the epipolar constraint x1^T F12 x2 = 0
/// (see ComputeF12): a candidate x2 must lie within the chi-square bound of the
/// epipolar line of x1, scaled by the position variance of its level
/// (`level_sigma2[octave]`, ORBextractor::LevelSigma2()). Keypoints with
/// usable1[i] / usable2[j] false are skipped (empty vector: all usable), e.g.
/// those that already observe a map point. Best per target, ratio test and
/// orientation check as above. Returns (i1, i2) pairs sorted by i1.
std::vector<std::pair<int, int>> SearchEpipolar(const std::vector<cv::KeyPoint>& keypoints1,
                                                const cv::Mat& descriptors1, const KeypointGrid& grid2,
                                                const cv::Mat& descriptors2, const Mat3& F12,
                                                const std::vector<float>& level_sigma2,
                                                const EpipolarMatchOptions& options,
                                                const std::vector<bool>& usable1 = {},
                                                const std::vector<bool>& usable2 = {});

}  // namespace fwslam
