#pragma once
// Procedural textured test images (multi-scale noise plus random shapes) for
// the feature tests and the feature benchmark, until rendered sequences exist.

#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace fwslam {
namespace testing {

/// A deterministic CV_8UC1 image of the given size: uniform noise summed over
/// octaves from coarse (1/64 of the width) to fine (2 px), overlaid with
/// filled rectangles, discs and lines of random grey levels.
inline cv::Mat ProceduralTexture(cv::Size size, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat accumulator = cv::Mat::zeros(size, CV_32F);
  float weight_sum = 0.f;
  float weight = 1.f;
  for (int cell = std::max(2, size.width / 64); cell >= 2; cell /= 2) {
    cv::Mat coarse(std::max(2, size.height / cell), std::max(2, size.width / cell), CV_32F);
    rng.fill(coarse, cv::RNG::UNIFORM, 0.f, 1.f);
    cv::Mat upsampled;
    cv::resize(coarse, upsampled, size, 0, 0, cv::INTER_CUBIC);
    accumulator += weight * upsampled;
    weight_sum += weight;
    weight *= 0.65f;
  }
  cv::Mat image;
  accumulator.convertTo(image, CV_8U, 255.0 / weight_sum);
  const int scale = std::max(1, size.width / 640);
  const int shapes = 12 * (size.area() / (640 * 480) + 1);
  for (int i = 0; i < shapes; ++i) {
    const cv::Point centre(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const cv::Scalar grey(rng.uniform(0, 256));
    switch (i % 3) {
      case 0: {
        const cv::Point half(rng.uniform(5, 40) * scale, rng.uniform(5, 40) * scale);
        cv::rectangle(image, centre - half, centre + half, grey, cv::FILLED);
        break;
      }
      case 1:
        cv::circle(image, centre, rng.uniform(4, 30) * scale, grey, cv::FILLED, cv::LINE_AA);
        break;
      default: {
        const cv::Point end(rng.uniform(0, size.width), rng.uniform(0, size.height));
        cv::line(image, centre, end, grey, rng.uniform(1, 4) * scale, cv::LINE_AA);
        break;
      }
    }
  }
  return image;
}

}  // namespace testing
}  // namespace fwslam
