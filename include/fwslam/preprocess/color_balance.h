#pragma once
// CIELAB a/b colour balance compensation (paper Sec. III.C, Eqs. 13-14).
//
// OpenCV's 8-bit CIELAB stores a and b offset by 128, so neutral grey is
// a = b = 128. We work on the signed chroma a' = a - 128, b' = b - 128, where
// neutral is 0. Eq. 13 gives the channel means. Eq. 14 compensates one chroma
// channel by the normalised difference of the two means; on signed axes that
// ratio is undefined when the means cancel, so we take its intent — move
// each channel's mean toward the neutral reference — and apply it as a shift
// a'_c = a' - strength * mean(a'), b'_c = b' - strength * mean(b'),
// weighted per pixel by its lightness relative to the mean lightness (the
// I_a factor of Eq. 14: bright pixels carry the cast most visibly), and
// normalised so the mean shift equals strength * mean.

#include <opencv2/core.hpp>

namespace fwslam {

struct ColorBalanceConfig {
  double strength = 0.9;         ///< Fraction of the mean cast removed (1 = grey world), dimensionless.
  double lightness_weight = 0.5; ///< 0: uniform shift; 1: shift proportional to L / mean(L).
  void Check() const;
};

class ColorBalance {
 public:
  explicit ColorBalance(const ColorBalanceConfig& config);
  /// CV_8UC3 BGR in and out.
  cv::Mat Apply(const cv::Mat& bgr) const;
  /// Balances the a/b planes of an 8-bit CIELAB image in place.
  void BalanceLab(cv::Mat* lab) const;
  /// Means of the signed a' and b' of a BGR image (Eq. 13), for diagnostics and tests.
  static cv::Vec2d SignedChromaMeans(const cv::Mat& bgr);

 private:
  ColorBalanceConfig config_;
};

}  // namespace fwslam
