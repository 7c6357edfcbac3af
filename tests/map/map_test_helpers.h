#pragma once
// Helpers shared by the map and matching tests: random descriptors, frames
// built from hand-placed keypoints, and a small synthetic scene.

#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/types.h"
#include "fwslam/features/descriptor.h"
#include "fwslam/map/frame.h"

namespace fwslam::test {

inline PinholeIntrinsics TestIntrinsics() {
  PinholeIntrinsics K;
  K.fx = 500;
  K.fy = 500;
  K.cx = 320;
  K.cy = 180;
  return K;
}
constexpr int kTestWidth = 640;
constexpr int kTestHeight = 360;

/// One random 32-byte descriptor row.
inline cv::Mat RandomDescriptor(std::mt19937& rng) {
  cv::Mat row(1, kDescriptorBytes, CV_8U);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < kDescriptorBytes; ++i) row.at<uint8_t>(0, i) = static_cast<uint8_t>(byte(rng));
  return row;
}

/// Copy of `row` with `bits` distinct random bits flipped.
inline cv::Mat FlipBits(const cv::Mat& row, int bits, std::mt19937& rng) {
  cv::Mat out = row.clone();
  std::vector<int> positions(kDescriptorBytes * 8);
  for (size_t i = 0; i < positions.size(); ++i) positions[i] = static_cast<int>(i);
  std::shuffle(positions.begin(), positions.end(), rng);
  for (int b = 0; b < bits; ++b) {
    out.at<uint8_t>(0, positions[static_cast<size_t>(b)] / 8) ^=
        static_cast<uint8_t>(1u << (positions[static_cast<size_t>(b)] % 8));
  }
  return out;
}

/// A keypoint at (x, y) of the given level and angle (degrees).
inline cv::KeyPoint MakeKeypoint(double x, double y, int octave, float angle = 0.f) {
  cv::KeyPoint kp(static_cast<float>(x), static_cast<float>(y), 31.f, angle);
  kp.octave = octave;
  return kp;
}

/// A pinhole-path frame (640 x 360) from keypoints and descriptor rows.
inline Frame MakeFrame(uint64_t id, const std::vector<cv::KeyPoint>& keypoints,
                       const std::vector<cv::Mat>& descriptors, const SE3& T_c_w,
                       const ScalePyramid& pyramid = ScalePyramid::Make(8, 1.2)) {
  FrameFeatures features;
  features.keypoints = keypoints;
  features.descriptors = cv::Mat(0, kDescriptorBytes, CV_8U);
  for (const cv::Mat& row : descriptors) features.descriptors.push_back(row);
  features.pyramid = pyramid;
  Frame frame(FrameId(id), static_cast<double>(id), std::move(features), TestIntrinsics(), kTestWidth,
              kTestHeight);
  frame.SetPose(T_c_w);
  return frame;
}

/// Frame with n keypoints spread on a grid and random descriptors.
inline Frame MakeGridFrame(uint64_t id, size_t n, const SE3& T_c_w, std::mt19937& rng) {
  std::vector<cv::KeyPoint> keypoints;
  std::vector<cv::Mat> descriptors;
  for (size_t i = 0; i < n; ++i) {
    keypoints.push_back(MakeKeypoint(10.0 + static_cast<double>(i % 60) * 10.0,
                                     10.0 + static_cast<double>(i / 60) * 10.0, 0));
    descriptors.push_back(RandomDescriptor(rng));
  }
  return MakeFrame(id, keypoints, descriptors, T_c_w);
}

/// Camera looking along +z of the world from `center`, rotated by small angles.
inline SE3 CameraPose(const Vec3& center, const Vec3& rotation_vector = Vec3::Zero()) {
  SE3 T_w_c = SE3::Identity();
  T_w_c.linear() = ExpSO3(rotation_vector);
  T_w_c.translation() = center;
  return T_w_c.inverse();
}

}  // namespace fwslam::test
