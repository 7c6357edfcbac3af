#pragma once
// Local adaptive contrast enhancement (paper Sec. III.C, Eqs. 9-12).
//
// Local block mean u_B (Eq. 9) and variance sigma_B^2 (Eq. 10) from box
// filters, so the cost does not depend on the block size. They vary slowly
// over a block, so they are computed on an image downscaled by
// statistics_downscale and interpolated back (bilinear). The gain (Eq. 11) is
//   alpha = gain * max(global_std, min_reference_std) / max(local_std, min_local_std),
// i.e. each block's contrast is pulled toward the frame's (at least
// min_reference_std, so a dark low-contrast frame is lifted too), kept in
// [1, beta]: it never reduces contrast and is cut off at beta (Eq. 11).
// Then L_E = u_B + alpha (L - u_B), and a guided filter (Eq. 12,
// cv::ximgproc::guidedFilter, the enhanced image normalised to [0, 1] as its
// own guide) removes the amplified noise while keeping edges.
// Grey images directly; colour through the L channel of CIELAB.

#include <opencv2/core.hpp>

namespace fwslam {

struct ContrastEnhancerConfig {
  int block_size_px = 33;           ///< Side of the local block B, full-resolution pixels.
  int statistics_downscale = 4;     ///< Block statistics computed at 1/this resolution.
  double gain = 1.5;                ///< c in the gain formula (dimensionless).
  double beta = 3.0;                ///< Enhancement cutoff factor beta of Eq. 11 (max gain).
  double min_reference_std = 24.0;  ///< Floor of the reference (global) std, grey levels.
  double min_local_std = 2.0;       ///< Floor of the local std (flat areas), grey levels.
  int guided_radius_px = 2;         ///< Guided filter radius, pixels (0 = no filtering).
  double guided_eps = 4e-4;         ///< Guided filter regulariser, in [0,1]-normalised units^2 (~5 grey levels).
  void Check() const;
};

class ContrastEnhancer {
 public:
  explicit ContrastEnhancer(const ContrastEnhancerConfig& config);
  /// CV_8UC1 in, CV_8UC1 out.
  cv::Mat EnhanceGrey(const cv::Mat& grey) const;
  /// CV_8UC3 BGR in and out; enhances the CIELAB L channel only.
  cv::Mat EnhanceColour(const cv::Mat& bgr) const;
  /// Enhances the L plane of an 8-bit CIELAB image in place.
  void EnhanceLab(cv::Mat* lab) const;

 private:
  ContrastEnhancerConfig config_;
};

}  // namespace fwslam
