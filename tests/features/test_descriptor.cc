#include <gtest/gtest.h>

#include <algorithm>

#include "fwslam/features/descriptor.h"

namespace fwslam {
namespace {

TEST(Descriptor, HammingDistanceCountsDifferingBits) {
  cv::Mat a = cv::Mat::zeros(1, kDescriptorBytes, CV_8U);
  cv::Mat b = a.clone();
  b.at<uint8_t>(0, 0) = 0xFF;
  b.at<uint8_t>(0, 31) = 0x01;
  EXPECT_EQ(DescriptorDistance(a, 0, b, 0), 9);
  EXPECT_EQ(DescriptorDistance(a, 0, a, 0), 0);
}

TEST(RotationHistogram, RejectsMatchesOutsideTheDominantRotation) {
  RotationHistogram histogram;
  for (int i = 0; i < 20; ++i) histogram.Add(10.f, i);     // Dominant rotation.
  for (int i = 20; i < 24; ++i) histogram.Add(-350.f, i);  // Same bin as 10 deg.
  histogram.Add(100.f, 24);                                // Small secondary bin: 1 < 0.1 * 24.
  histogram.Add(200.f, 25);
  for (int i = 26; i < 30; ++i) histogram.Add(300.f, i);   // Secondary bin kept: 4 >= 2.4.
  std::vector<int> rejected = histogram.Rejected();
  std::sort(rejected.begin(), rejected.end());
  EXPECT_EQ(rejected, (std::vector<int>{24, 25}));
}

}  // namespace
}  // namespace fwslam
