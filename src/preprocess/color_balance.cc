#include "fwslam/preprocess/color_balance.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {
constexpr double kChromaZero = 128.0;  // OpenCV's 8-bit Lab offset of a and b.
}

void ColorBalanceConfig::Check() const {
  if (!(strength >= 0 && strength <= 1)) throw Error("ColorBalanceConfig: strength must be in [0, 1]");
  if (!(lightness_weight >= 0 && lightness_weight <= 1))
    throw Error("ColorBalanceConfig: lightness_weight must be in [0, 1]");
}

ColorBalance::ColorBalance(const ColorBalanceConfig& config) : config_(config) { config_.Check(); }

void ColorBalance::BalanceLab(cv::Mat* lab) const {
  if (lab->empty() || lab->type() != CV_8UC3) throw Error("ColorBalance: expects a CV_8UC3 Lab image");
  const cv::Scalar means = cv::mean(*lab);  // Eq. 13 (L, a, b).
  const double shift_a = config_.strength * (means[1] - kChromaZero);
  const double shift_b = config_.strength * (means[2] - kChromaZero);
  const double mean_l = std::max(means[0], 1.0);
  const double w = config_.lightness_weight;
  for (int v = 0; v < lab->rows; ++v) {
    cv::Vec3b* row = lab->ptr<cv::Vec3b>(v);
    for (int u = 0; u < lab->cols; ++u) {
      // Eq. 14 as a shift toward neutral, weighted (1 - w) + w * L / mean(L),
      // whose mean over the image is 1.
      const double weight = (1.0 - w) + w * row[u][0] / mean_l;
      row[u][1] = cv::saturate_cast<uchar>(row[u][1] - weight * shift_a);
      row[u][2] = cv::saturate_cast<uchar>(row[u][2] - weight * shift_b);
    }
  }
}

cv::Mat ColorBalance::Apply(const cv::Mat& bgr) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("ColorBalance: expects a CV_8UC3 BGR image");
  cv::Mat lab;
  cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
  BalanceLab(&lab);
  cv::Mat out;
  cv::cvtColor(lab, out, cv::COLOR_Lab2BGR);
  return out;
}

cv::Vec2d ColorBalance::SignedChromaMeans(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("ColorBalance: expects a CV_8UC3 BGR image");
  cv::Mat lab;
  cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
  const cv::Scalar means = cv::mean(lab);
  return {means[1] - kChromaZero, means[2] - kChromaZero};
}

}  // namespace fwslam
