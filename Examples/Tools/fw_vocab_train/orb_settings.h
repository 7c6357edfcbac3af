#pragma once
// The ORB detector of the vocabulary tools: OpenCV ORB with the settings of the
// project's ORBextractor (scale factor 1.2, 8 levels, FAST threshold 20). The
// project's extractor computes its descriptors with the same OpenCV code, so
// vocabulary and tracking descriptors are compatible.

#include <opencv2/features2d.hpp>

namespace fw_vocab {

constexpr float kOrbScaleFactor = 1.2f;  // between pyramid levels
constexpr int kOrbLevels = 8;            // pyramid levels
constexpr int kOrbPatchSize = 31;        // px, rotated-BRIEF patch (and the border kept free)
constexpr int kOrbFastThreshold = 20;    // grey levels

inline cv::Ptr<cv::ORB> CreateOrb(int features) {
  return cv::ORB::create(features, kOrbScaleFactor, kOrbLevels, kOrbPatchSize, 0, 2, cv::ORB::HARRIS_SCORE,
                         kOrbPatchSize, kOrbFastThreshold);
}

}  // namespace fw_vocab
