#pragma once
// Local adaptive contrast enhancement (paper Sec. III.C, Eqs. 9-12).
//
// Local block mean u_B (Eq. 9) and variance sigma_B^2 (Eq. 10) from box
// filters, so the cost does not depend on the block size. The gain (Eq. 11) is
//   alpha = min(gain * max(global_std, min_reference_std) / local_std,
//               headroom / (headroom_sigmas * local_std))  clamped to [1, beta],
// local_std floored at min_local_std: each block's contrast is pulled toward
// the frame's (at least min_reference_std, so a dark low-contrast frame is
// raised too), limited so headroom_sigmas amplified local stds still fit
// between the block mean and 0 or 255 (headroom = distance to the nearer
// one; this bounds clipping), never below 1 and cut off at beta (Eq. 11).
// L_E = u'_B + alpha (L - u_B), where u'_B = u_B + mean_lift * (mean_target -
// global mean) lifts dark frames (mean_lift 0 gives Eq. 11 exactly); then the guided filter of Eq. 12,
// q = kappa * L_NE + nu with the enhanced image normalised to [0, 1] as its own
// guide, removes the amplified noise while keeping edges.
//
// Speed (the front-end budget is ~10 ms per 1080p frame): u_B, alpha and the
// guided filter all work on the image downscaled by `downscale`; the filter
// is cv::ximgproc::guidedFilter (radius guided_radius_px / downscale). The
// result is carried back to full resolution as a per-pixel affine map of the
// input with smooth coefficients, q = A(x) L + B(x), as in He & Sun's fast
// guided filter: A = alpha kappa, kappa = var_E / (var_E + eps) the filter's
// edge gate on the block variance of the enhanced image (the share of the
// detail finer than the low resolution that is kept: ~1 on edges and texture,
// ~0 on flat noise), and B such that q equals the filtered image at the
// low-resolution samples. A and B are interpolated bilinearly (horizontally
// once per low-resolution row, vertically per output row) in one SIMD pass
// at full resolution. At downscale 1, q is cv::ximgproc::guidedFilter of the
// Eq. 11 image exactly.
// Block size: ORB describes a corner by intensity comparisons over a 31 px
// patch at each pyramid level, up to 31 * 1.2^7 = 111 level-0 pixels at the
// coarsest (ORB-SLAM's 8 levels, scale 1.2). Eq. 11 is affine, and so keeps
// those comparisons, only where alpha and u_B are nearly constant over the
// patch; a block smaller than the patch lets them change inside it, and as
// the view moves, rotates and scales with the flapping, the same corner gets
// a different map in consecutive frames and its descriptor bits flip. A
// 129 px block covers the coarsest patch (test_enhancer_consistency); the
// default stays 33 px until the flights it was measured on agree (issue #18:
// 129 closed the bright test circle's loop in 3 of 3 runs instead of 1, but a
// dark flight with lagging auto-exposure then lost its scale, docs/benchmarks.md).
// Grey images directly; colour through the L channel of CIELAB.

#include <opencv2/core.hpp>

namespace fwslam {

struct ContrastEnhancerConfig {
  int block_size_px = 33;           ///< Side of the local block B, full-resolution pixels (see above).
  int downscale = 4;                ///< Statistics and filter coefficients at 1/this resolution.
  double gain = 1.5;                ///< c in the gain formula (dimensionless).
  double beta = 3.0;                ///< Enhancement cutoff factor beta of Eq. 11 (max gain).
  double min_reference_std = 24.0;  ///< Floor of the reference (global) std, grey levels.
  double min_local_std = 2.0;       ///< Floor of the local std (flat areas), grey levels.
  double headroom_sigmas = 2.0;     ///< Amplified local stds that must fit in [0, 255] (bounds clipping).
  double mean_target = 110.0;       ///< Global brightness the block means are lifted toward, grey levels.
  double mean_lift = 0.5;           ///< Fraction of the gap to mean_target closed (0 = Eq. 11 as printed).
  int guided_radius_px = 4;         ///< Guided filter radius, full-resolution pixels (0 = none).
  double guided_eps = 4e-4;         ///< Guided filter regulariser, in [0,1]-normalised units^2 (~5 grey levels).
  void Check() const;
};

class ContrastEnhancer {
 public:
  explicit ContrastEnhancer(const ContrastEnhancerConfig& config);
  // The enhancer keeps its working images between calls (no per-frame
  // allocation: on this class of machine a fresh 1080p buffer costs more in
  // page faults than the enhancement), so one enhancer serves one thread.

  /// CV_8UC1 in, CV_8UC1 out.
  cv::Mat EnhanceGrey(const cv::Mat& grey);
  /// The same into `out` (reallocated only when its size or type differs;
  /// may be `grey` itself).
  void EnhanceGrey(const cv::Mat& grey, cv::Mat* out);
  /// CV_8UC3 BGR in and out; enhances the CIELAB L channel only.
  cv::Mat EnhanceColour(const cv::Mat& bgr);
  /// Enhances the L plane of an 8-bit CIELAB image in place.
  void EnhanceLab(cv::Mat* lab);

 private:
  /// A (dimensionless) and B (grey levels) of q = A L + B from the
  /// low-resolution image L in [0, 1] units.
  void Coefficients(const cv::Mat& L, cv::Mat* A, cv::Mat* B);
  static void AffineRow(const float* a0, const float* a1, const float* b0, const float* b1, float fy,
                        const uchar* l, uchar* out, int width);

  ContrastEnhancerConfig config_;
  struct Scratch {
    cv::Mat small, L, mean, mean_sq, enhanced, filtered, A, B;  ///< Low resolution.
    cv::Mat wide_a, wide_b;  ///< A, B upsampled horizontally (full width, low-resolution rows).
  } scratch_;
};

}  // namespace fwslam
