// ContrastEnhancer (Eqs. 9-12) and ColorBalance (Eqs. 13-14).
#include <gtest/gtest.h>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/edge_filter.hpp>

#include "fwslam/core/error.h"
#include "fwslam/preprocess/color_balance.h"
#include "fwslam/preprocess/contrast_enhancer.h"
#include "synthetic_rotation.h"

namespace fwslam {
namespace {

constexpr int kFastThreshold = 20;  // ORB-SLAM3's initial FAST threshold.

struct CornerStats {
  size_t corners = 0;
  int cells = 0;
};

CornerStats Corners(const cv::Mat& grey) {
  std::vector<cv::KeyPoint> keypoints;
  cv::FAST(grey, keypoints, kFastThreshold, true);
  constexpr int kCell = 40;
  const int cols = grey.cols / kCell, rows = grey.rows / kCell;
  std::vector<bool> covered(cols * rows, false);
  for (const auto& k : keypoints) {
    const int i = static_cast<int>(k.pt.x) / kCell, j = static_cast<int>(k.pt.y) / kCell;
    if (i < cols && j < rows) covered[j * cols + i] = true;
  }
  return {keypoints.size(), static_cast<int>(std::count(covered.begin(), covered.end(), true))};
}

double SaturatedFraction(const cv::Mat& grey) {
  const int saturated = cv::countNonZero(grey == 0) + cv::countNonZero(grey == 255);
  return static_cast<double>(saturated) / grey.total();
}

cv::Mat Dark(const cv::Mat& texture, double scale, double offset, int seed) {
  cv::Mat dark;
  texture.convertTo(dark, CV_16S, scale, offset);
  cv::Mat noise(texture.size(), CV_16S);
  cv::RNG(seed).fill(noise, cv::RNG::NORMAL, 0, 1.5);
  dark += noise;
  dark.convertTo(dark, CV_8U);
  return dark;
}

TEST(ContrastEnhancer, DarkLowContrastFrameGainsCornersAndCoverage) {
  const cv::Mat texture = testing::MakeTexture(cv::Size(640, 360), 21);
  const cv::Mat dark = Dark(texture, 0.2, 12.0, 5);
  const cv::Mat enhanced = ContrastEnhancer({}).EnhanceGrey(dark);
  const CornerStats before = Corners(dark), after = Corners(enhanced);
  std::cout << "FAST corners " << before.corners << " -> " << after.corners << ", cells " << before.cells
            << " -> " << after.cells << " of 144, saturated " << SaturatedFraction(enhanced) << "\n";
  EXPECT_GT(after.corners, 3 * before.corners + 100);
  EXPECT_GT(after.cells, before.cells + 40);
  EXPECT_LT(SaturatedFraction(enhanced), 0.02);
}

TEST(ContrastEnhancer, NormalFrameNoClippingBlowUp) {
  const cv::Mat texture = testing::MakeTexture(cv::Size(640, 360), 22);
  const cv::Mat enhanced = ContrastEnhancer({}).EnhanceGrey(texture);
  EXPECT_LT(SaturatedFraction(enhanced), SaturatedFraction(texture) + 0.03);
  EXPECT_GE(Corners(enhanced).cells, Corners(texture).cells);
}

TEST(ContrastEnhancer, AtFullResolutionIsOpenCVGuidedFilterOfTheEnhancedImage) {
  // At downscale 1 the enhancement is exactly Eq. 12 (cv::ximgproc::guidedFilter,
  // self-guided) applied to the Eq. 11 image (the enhancer without the filter).
  const cv::Mat dark = Dark(testing::MakeTexture(cv::Size(320, 200), 23), 0.3, 20.0, 3);
  ContrastEnhancerConfig config;
  config.downscale = 1;
  config.guided_radius_px = 0;
  const cv::Mat plain = ContrastEnhancer(config).EnhanceGrey(dark);
  cv::Mat enhanced;
  plain.convertTo(enhanced, CV_32F, 1.0 / 255.0);
  config.guided_radius_px = 3;
  const cv::Mat ours = ContrastEnhancer(config).EnhanceGrey(dark);
  cv::Mat filtered, reference;
  cv::ximgproc::guidedFilter(enhanced, enhanced, filtered, config.guided_radius_px, config.guided_eps);
  filtered.convertTo(reference, CV_8U, 255.0);
  // The reference filters the 8-bit rounded Eq. 11 image, ours the exact one.
  cv::Mat diff;
  cv::absdiff(ours, reference, diff);
  double max_diff = 0.0;
  cv::minMaxLoc(diff, nullptr, &max_diff);
  EXPECT_LE(max_diff, 2.0);
  EXPECT_LT(cv::mean(diff)[0], 0.3);
  // And the filter does something: it smooths the amplified noise.
  cv::absdiff(ours, plain, diff);
  EXPECT_GT(cv::mean(diff)[0], 0.5);
}

TEST(ContrastEnhancer, ColourEnhancesLightnessOnly) {
  cv::Mat bgr;
  cv::cvtColor(Dark(testing::MakeTexture(cv::Size(320, 200), 24), 0.3, 20.0, 6), bgr, cv::COLOR_GRAY2BGR);
  bgr += cv::Scalar(0, 10, 25);  // A warm tint that must survive.
  const cv::Mat out = ContrastEnhancer({}).EnhanceColour(bgr);
  const cv::Vec2d before = ColorBalance::SignedChromaMeans(bgr), after = ColorBalance::SignedChromaMeans(out);
  EXPECT_NEAR(after[0], before[0], 2.0);
  EXPECT_NEAR(after[1], before[1], 2.0);
  cv::Scalar mean_before, std_before, mean_after, std_after;
  cv::Mat lab_before, lab_after;
  cv::cvtColor(bgr, lab_before, cv::COLOR_BGR2Lab);
  cv::cvtColor(out, lab_after, cv::COLOR_BGR2Lab);
  cv::meanStdDev(lab_before, mean_before, std_before);
  cv::meanStdDev(lab_after, mean_after, std_after);
  EXPECT_GT(std_after[0], 1.8 * std_before[0]);
}

TEST(ContrastEnhancer, RejectsBadConfigAndInput) {
  ContrastEnhancerConfig config;
  config.beta = 0.5;
  try {
    ContrastEnhancer enhancer(config);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "ContrastEnhancerConfig: beta must be >= 1");
  }
  EXPECT_THROW(ContrastEnhancer({}).EnhanceGrey(cv::Mat(10, 10, CV_8UC3)), Error);
}

TEST(ColorBalance, RemovesSyntheticCast) {
  // A neutral textured scene under a blue-green cast.
  cv::Mat bgr;
  cv::cvtColor(testing::MakeTexture(cv::Size(320, 200), 25), bgr, cv::COLOR_GRAY2BGR);
  const cv::Vec2d neutral = ColorBalance::SignedChromaMeans(bgr);
  ASSERT_NEAR(neutral[0], 0.0, 0.5);
  ASSERT_NEAR(neutral[1], 0.0, 0.5);
  cv::Mat cast;
  cv::multiply(bgr, cv::Scalar(1.25, 1.1, 0.75), cast);
  const cv::Vec2d before = ColorBalance::SignedChromaMeans(cast);
  ASSERT_GT(std::hypot(before[0], before[1]), 10.0);
  ColorBalanceConfig full;
  full.strength = 1.0;
  const cv::Vec2d after_full = ColorBalance::SignedChromaMeans(ColorBalance(full).Apply(cast));
  EXPECT_NEAR(after_full[0], 0.0, 1.0);
  EXPECT_NEAR(after_full[1], 0.0, 1.0);
  // The default leaves 10 % of the cast (strength 0.9).
  const cv::Vec2d after = ColorBalance::SignedChromaMeans(ColorBalance({}).Apply(cast));
  EXPECT_LT(std::hypot(after[0], after[1]), 0.15 * std::hypot(before[0], before[1]) + 0.5);
  std::cout << "cast a/b " << before[0] << "/" << before[1] << " -> " << after[0] << "/" << after[1] << "\n";
}

}  // namespace
}  // namespace fwslam
