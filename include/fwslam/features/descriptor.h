#pragma once
// 256-bit binary (rotated-BRIEF) descriptors: one row of 32 bytes (CV_8U) per
// keypoint, as OpenCV's ORB computes them.

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include <opencv2/core.hpp>

namespace fwslam {

constexpr int kDescriptorBytes = 32;

/// Hamming distance between two 32-byte descriptors.
inline int DescriptorDistance(const uint8_t* a, const uint8_t* b) {
  int distance = 0;
  for (int i = 0; i < kDescriptorBytes; i += 8) {
    uint64_t wa, wb;
    std::memcpy(&wa, a + i, 8);
    std::memcpy(&wb, b + i, 8);
    distance += __builtin_popcountll(wa ^ wb);
  }
  return distance;
}

/// Hamming distance between row `ia` of `a` and row `ib` of `b` (CV_8U, 32 columns).
inline int DescriptorDistance(const cv::Mat& a, int ia, const cv::Mat& b, int ib) {
  return DescriptorDistance(a.ptr<uint8_t>(ia), b.ptr<uint8_t>(ib));
}

/// Orientation consistency check for a set of matches: histogram of the
/// keypoint-angle differences; matches outside the (up to) three most populated
/// bins are rejected, because a true set of matches shares one image rotation.
class RotationHistogram {
 public:
  static constexpr int kBins = 30;

  /// angle_difference_deg is angle(keypoint in image 2) - angle(keypoint in image 1).
  void Add(float angle_difference_deg, int match_index) {
    float angle = angle_difference_deg;
    while (angle < 0.f) angle += 360.f;
    while (angle >= 360.f) angle -= 360.f;
    int bin = static_cast<int>(angle * kBins / 360.f);
    if (bin >= kBins) bin = kBins - 1;
    bins_[static_cast<size_t>(bin)].push_back(match_index);
  }

  /// Indices of matches not in the dominant bins. A secondary bin counts only if
  /// it holds at least `secondary_ratio` of the largest bin's matches.
  std::vector<int> Rejected(float secondary_ratio = 0.1f) const {
    std::array<size_t, 3> top{kBins, kBins, kBins};
    for (size_t bin = 0; bin < bins_.size(); ++bin) {
      const size_t count = bins_[bin].size();
      if (top[0] == kBins || count > bins_[top[0]].size()) {
        top = {bin, top[0], top[1]};
      } else if (top[1] == kBins || count > bins_[top[1]].size()) {
        top = {top[0], bin, top[1]};
      } else if (top[2] == kBins || count > bins_[top[2]].size()) {
        top[2] = bin;
      }
    }
    const size_t largest = top[0] == kBins ? 0 : bins_[top[0]].size();
    auto kept = [&](size_t bin) {
      if (bin == top[0]) return true;
      const bool is_secondary = bin == top[1] || bin == top[2];
      return is_secondary && bins_[bin].size() >= secondary_ratio * static_cast<float>(largest);
    };
    std::vector<int> rejected;
    for (size_t bin = 0; bin < bins_.size(); ++bin) {
      if (kept(bin)) continue;
      rejected.insert(rejected.end(), bins_[bin].begin(), bins_[bin].end());
    }
    return rejected;
  }

 private:
  std::array<std::vector<int>, kBins> bins_;
};

}  // namespace fwslam
