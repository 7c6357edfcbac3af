// Issue #18: the enhancement must look the same to ORB in consecutive frames.
// Two views of one dark, noisy scene a flapping beat apart (rotated and
// scaled about the centre, fresh sensor noise in each): the descriptors of the
// same corners must stay as close with the enhancer as without it (within one
// bit of 256), closer than with a block smaller than ORB's coarser patches,
// and the enhancer must find at least as many of those corners again.

#include <gtest/gtest.h>

#include <cstdio>

#include <opencv2/core/hal/hal.hpp>
#include <opencv2/imgproc.hpp>

#include "fwslam/features/orb_extractor.h"
#include "fwslam/preprocess/contrast_enhancer.h"
#include "synthetic_rotation.h"

namespace fwslam {
namespace {

constexpr double kViewRotationDeg = 2.0;  // ~ the flapping pitch swing between two frames.
constexpr double kViewScale = 1.03;       // ~ a frame's forward motion at low altitude.
constexpr double kMatchRadiusPx = 1.5;    // A corner's predicted and found positions agree within this.
constexpr double kDarkScale = 0.25, kDarkOffset = 12.0, kNoiseStd = 2.0;  // Grey levels.

struct SameCorners {
  int pairs = 0;
  double mean_hamming = 0;
};

cv::Mat DarkNoisy(const cv::Mat& texture, int seed) {
  cv::Mat dark;
  texture.convertTo(dark, CV_16S, kDarkScale, kDarkOffset);
  cv::Mat noise(texture.size(), CV_16S);
  cv::RNG(seed).fill(noise, cv::RNG::NORMAL, 0, kNoiseStd);
  dark += noise;
  dark.convertTo(dark, CV_8U);
  return dark;
}

// Corners of `a` found again in `b` at their position under `a_to_b` (same
// pyramid level), and the mean Hamming distance of their descriptors.
SameCorners Compare(const cv::Mat& a, const cv::Mat& b, const cv::Mat& a_to_b) {
  ORBextractor orb(ORBextractorConfig{});
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  orb.Extract(a, cv::Mat(), &ka, &da);
  orb.Extract(b, cv::Mat(), &kb, &db);
  SameCorners out;
  const cv::Matx23d M(a_to_b);
  for (size_t i = 0; i < ka.size(); ++i) {
    const cv::Point2d p = M * cv::Vec3d(ka[i].pt.x, ka[i].pt.y, 1.0);
    int best = -1;
    double best_d2 = kMatchRadiusPx * kMatchRadiusPx;
    for (size_t j = 0; j < kb.size(); ++j) {
      if (kb[j].octave != ka[i].octave) continue;
      const double dx = kb[j].pt.x - p.x, dy = kb[j].pt.y - p.y;
      if (dx * dx + dy * dy < best_d2) best_d2 = dx * dx + dy * dy, best = static_cast<int>(j);
    }
    if (best < 0) continue;
    out.mean_hamming += cv::hal::normHamming(da.ptr<uchar>(static_cast<int>(i)), db.ptr<uchar>(best), da.cols);
    ++out.pairs;
  }
  if (out.pairs > 0) out.mean_hamming /= out.pairs;
  return out;
}

TEST(ContrastEnhancer, SameCornersKeepTheirDescriptorsAcrossAFlappingBeat) {
  const cv::Size size(640, 360);
  const cv::Mat texture = testing::MakeTexture(size, 31);
  const cv::Mat a_to_b = cv::getRotationMatrix2D(cv::Point2f(size.width / 2.0f, size.height / 2.0f),
                                                 kViewRotationDeg, kViewScale);
  cv::Mat texture_b;
  cv::warpAffine(texture, texture_b, a_to_b, size, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  const cv::Mat a = DarkNoisy(texture, 1), b = DarkNoisy(texture_b, 2);
  const SameCorners raw = Compare(a, b, a_to_b);
  ContrastEnhancerConfig covering_block;
  covering_block.block_size_px = 129;  // Covers ORB's coarsest patch, 31 * 1.2^7 px.
  ContrastEnhancer enhancer{covering_block};
  const cv::Mat ea = enhancer.EnhanceGrey(a), eb = enhancer.EnhanceGrey(b);
  const SameCorners enhanced = Compare(ea, eb, a_to_b);
  ContrastEnhancerConfig small_block;
  small_block.block_size_px = 33;  // Today's default, smaller than ORB's coarser patches.
  ContrastEnhancer small{small_block};
  const SameCorners small_enhanced = Compare(small.EnhanceGrey(a), small.EnhanceGrey(b), a_to_b);
  std::printf("same corners: raw %d (Hamming %.1f), enhanced %d (%.1f), 33 px block %d (%.1f)\n", raw.pairs,
              raw.mean_hamming, enhanced.pairs, enhanced.mean_hamming, small_enhanced.pairs,
              small_enhanced.mean_hamming);
  EXPECT_GE(enhanced.pairs, raw.pairs);
  constexpr double kHammingMargin = 1.0;  // Bits of 256.
  EXPECT_LE(enhanced.mean_hamming, raw.mean_hamming + kHammingMargin);
  EXPECT_LT(enhanced.mean_hamming, small_enhanced.mean_hamming);
}

}  // namespace
}  // namespace fwslam
