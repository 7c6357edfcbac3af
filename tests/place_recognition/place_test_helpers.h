#pragma once
// Synthetic "places" for the place-recognition tests: a place is a set of
// random ORB-like descriptors at random keypoints; a view of it flips a few
// bits of each descriptor, rotates the keypoint angles and may drop or add
// features. Keyframes are built with the map module's API (Map::CreateKeyFrame,
// CreateMapPoint, AddObservation). Everything is seeded.

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "bow/vocabulary.h"
#include "fwslam/features/descriptor.h"
#include "fwslam/map/frame.h"
#include "fwslam/map/map.h"
#include "fwslam/place_recognition/orb_vocabulary.h"

#include "../map/map_test_helpers.h"

namespace fwslam::test {

/// The project's committed vocabulary, loaded once per test binary.
inline std::shared_ptr<const OrbVocabulary> ProjectVocabulary() {
  static const std::shared_ptr<const OrbVocabulary> vocabulary =
      OrbVocabulary::Load(std::string(FWSLAM_SOURCE_DIR) + "/Vocabulary/fw_orb_vocab.bin");
  return vocabulary;
}

struct Feature {
  cv::KeyPoint keypoint;
  std::array<uint8_t, kDescriptorBytes> descriptor{};
};

/// Flips `bits` distinct random bits of a descriptor.
inline void FlipBits(std::array<uint8_t, kDescriptorBytes>* descriptor, int bits, std::mt19937& rng) {
  std::vector<int> positions(kDescriptorBytes * 8);
  std::iota(positions.begin(), positions.end(), 0);
  std::shuffle(positions.begin(), positions.end(), rng);
  for (int b = 0; b < bits; ++b) {
    const int bit = positions[static_cast<size_t>(b)];
    (*descriptor)[static_cast<size_t>(bit / 8)] ^= static_cast<uint8_t>(1u << (bit % 8));
  }
}

/// n features at random positions and angles. Without a vocabulary the
/// descriptors are uniformly random; with one, each is the centre of a random
/// word with `spread_bits` bits flipped, which is how real ORB descriptors
/// relate to a vocabulary trained on them (uniform ones sit between words, so
/// a few flipped bits already change their word).
inline std::vector<Feature> RandomFeatures(size_t n, std::mt19937& rng, const bow::Vocabulary* vocabulary = nullptr,
                                           int spread_bits = 0) {
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<float> x(1.f, kTestWidth - 1.f), y(1.f, kTestHeight - 1.f), angle(0.f, 360.f);
  std::vector<Feature> out(n);
  for (Feature& f : out) {
    f.keypoint = cv::KeyPoint(x(rng), y(rng), 31.f, angle(rng));
    f.keypoint.octave = 0;
    if (vocabulary) {
      std::uniform_int_distribution<size_t> word(0, vocabulary->word_count() - 1);
      const uint8_t* centre = vocabulary->NodeDescriptor(vocabulary->WordNode(static_cast<bow::WordId>(word(rng))));
      std::copy(centre, centre + kDescriptorBytes, f.descriptor.begin());
      FlipBits(&f.descriptor, spread_bits, rng);
    } else {
      for (uint8_t& b : f.descriptor) b = static_cast<uint8_t>(byte(rng));
    }
  }
  return out;
}

/// Copy of `feature` with `bits` distinct random bits flipped and the angle
/// turned by rotation_deg.
inline Feature Perturb(const Feature& feature, int bits, float rotation_deg, std::mt19937& rng) {
  Feature out = feature;
  FlipBits(&out.descriptor, bits, rng);
  float angle = out.keypoint.angle + rotation_deg;
  while (angle >= 360.f) angle -= 360.f;
  while (angle < 0.f) angle += 360.f;
  out.keypoint.angle = angle;
  return out;
}

inline std::vector<Feature> PerturbAll(const std::vector<Feature>& features, int bits, float rotation_deg,
                                       std::mt19937& rng) {
  std::vector<Feature> out;
  out.reserve(features.size());
  for (const Feature& f : features) out.push_back(Perturb(f, bits, rotation_deg, rng));
  return out;
}

/// A frame at the world origin holding `features`.
inline Frame MakeFrame(uint64_t id, const std::vector<Feature>& features) {
  std::vector<cv::KeyPoint> keypoints;
  std::vector<cv::Mat> descriptors;
  for (const Feature& f : features) {
    keypoints.push_back(f.keypoint);
    cv::Mat row(1, kDescriptorBytes, CV_8U);
    std::copy(f.descriptor.begin(), f.descriptor.end(), row.ptr<uint8_t>());
    descriptors.push_back(row);
  }
  return MakeFrame(id, keypoints, descriptors, SE3::Identity());
}

/// A map with helpers to add keyframes whose keypoints all carry a map point.
class TestMap {
 public:
  TestMap() : map_(MapId(0), std::make_shared<IdSource>()) {}
  Map& map() { return map_; }

  /// Keyframe from `features`; keypoint i gets a new map point unless
  /// shared_points[i] (if given and non-null) names an existing one.
  std::shared_ptr<KeyFrame> AddKeyFrame(const std::vector<Feature>& features,
                                        const std::vector<std::shared_ptr<MapPoint>>& shared_points = {}) {
    const Frame frame = MakeFrame(next_frame_++, features);
    std::shared_ptr<KeyFrame> keyframe = map_.CreateKeyFrame(frame);
    for (size_t i = 0; i < features.size(); ++i) {
      std::shared_ptr<MapPoint> point = i < shared_points.size() ? shared_points[i] : nullptr;
      if (!point) point = map_.CreateMapPoint(Vec3(0, 0, 5), keyframe);
      map_.AddObservation(keyframe, i, point);
    }
    return keyframe;
  }

 private:
  Map map_;
  uint64_t next_frame_ = 0;
};

}  // namespace fwslam::test
