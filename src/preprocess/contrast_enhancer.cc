#include "fwslam/preprocess/contrast_enhancer.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/edge_filter.hpp>

#include "fwslam/core/error.h"

namespace fwslam {

void ContrastEnhancerConfig::Check() const {
  if (block_size_px < 3) throw Error("ContrastEnhancerConfig: block_size_px must be >= 3");
  if (statistics_downscale < 1) throw Error("ContrastEnhancerConfig: statistics_downscale must be >= 1");
  if (block_size_px < 2 * statistics_downscale)
    throw Error("ContrastEnhancerConfig: block_size_px must be at least twice statistics_downscale");
  if (!(gain > 0)) throw Error("ContrastEnhancerConfig: gain must be positive");
  if (!(beta >= 1)) throw Error("ContrastEnhancerConfig: beta must be >= 1");
  if (!(min_reference_std >= 0)) throw Error("ContrastEnhancerConfig: min_reference_std must be >= 0");
  if (!(min_local_std > 0)) throw Error("ContrastEnhancerConfig: min_local_std must be positive");
  if (guided_radius_px < 0) throw Error("ContrastEnhancerConfig: guided_radius_px must be >= 0");
  if (!(guided_eps > 0)) throw Error("ContrastEnhancerConfig: guided_eps must be positive");
}

ContrastEnhancer::ContrastEnhancer(const ContrastEnhancerConfig& config) : config_(config) {
  config_.Check();
}

cv::Mat ContrastEnhancer::EnhanceGrey(const cv::Mat& grey) const {
  if (grey.empty() || grey.type() != CV_8UC1) throw Error("ContrastEnhancer: expects a non-empty CV_8UC1 image");
  const int s = config_.statistics_downscale;
  cv::Mat small;
  if (s > 1) {
    cv::resize(grey, small, cv::Size((grey.cols + s - 1) / s, (grey.rows + s - 1) / s), 0, 0, cv::INTER_AREA);
  } else {
    small = grey;
  }
  cv::Mat small_f;
  small.convertTo(small_f, CV_32F);
  const int block = std::max(1, config_.block_size_px / s) | 1;
  cv::Mat mean, mean_sq;
  cv::boxFilter(small_f, mean, CV_32F, cv::Size(block, block), cv::Point(-1, -1), true, cv::BORDER_REFLECT);  // Eq. 9
  cv::sqrBoxFilter(small_f, mean_sq, CV_32F, cv::Size(block, block), cv::Point(-1, -1), true,
                   cv::BORDER_REFLECT);
  cv::Scalar global_mean, global_std;
  cv::meanStdDev(small_f, global_mean, global_std);
  const float reference = static_cast<float>(config_.gain * std::max(global_std[0], config_.min_reference_std));
  const float min_local = static_cast<float>(config_.min_local_std);
  const float beta = static_cast<float>(config_.beta);
  cv::Mat alpha(mean.size(), CV_32F);
  for (int v = 0; v < mean.rows; ++v) {
    const float* m = mean.ptr<float>(v);
    const float* m2 = mean_sq.ptr<float>(v);
    float* a = alpha.ptr<float>(v);
    for (int u = 0; u < mean.cols; ++u) {
      const float variance = std::max(0.0f, m2[u] - m[u] * m[u]);  // Eq. 10
      const float local_std = std::max(std::sqrt(variance), min_local);
      a[u] = std::clamp(reference / local_std, 1.0f, beta);       // Eq. 11 cutoff
    }
  }
  cv::Mat mean_full, alpha_full;
  if (s > 1) {
    cv::resize(mean, mean_full, grey.size(), 0, 0, cv::INTER_LINEAR);
    cv::resize(alpha, alpha_full, grey.size(), 0, 0, cv::INTER_LINEAR);
  } else {
    mean_full = mean;
    alpha_full = alpha;
  }
  // Eq. 11: L_E = u_B + alpha (L - u_B), normalised to [0, 1] for the guide.
  cv::Mat enhanced(grey.size(), CV_32F);
  constexpr float kToUnit = 1.0f / 255.0f;
  for (int v = 0; v < grey.rows; ++v) {
    const uchar* l = grey.ptr<uchar>(v);
    const float* m = mean_full.ptr<float>(v);
    const float* a = alpha_full.ptr<float>(v);
    float* e = enhanced.ptr<float>(v);
    for (int u = 0; u < grey.cols; ++u) {
      e[u] = std::clamp((m[u] + a[u] * (static_cast<float>(l[u]) - m[u])) * kToUnit, 0.0f, 1.0f);
    }
  }
  cv::Mat filtered = enhanced;
  if (config_.guided_radius_px > 0) {
    // Eq. 12: q = kappa * guide + nu per window, the normalised enhanced image as its own guide.
    cv::ximgproc::guidedFilter(enhanced, enhanced, filtered, config_.guided_radius_px, config_.guided_eps);
  }
  cv::Mat out;
  filtered.convertTo(out, CV_8U, 255.0);
  return out;
}

void ContrastEnhancer::EnhanceLab(cv::Mat* lab) const {
  if (lab->empty() || lab->type() != CV_8UC3) throw Error("ContrastEnhancer: expects a CV_8UC3 Lab image");
  cv::Mat L;
  cv::extractChannel(*lab, L, 0);
  const cv::Mat enhanced = EnhanceGrey(L);
  cv::insertChannel(enhanced, *lab, 0);
}

cv::Mat ContrastEnhancer::EnhanceColour(const cv::Mat& bgr) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("ContrastEnhancer: expects a CV_8UC3 BGR image");
  cv::Mat lab;
  cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
  EnhanceLab(&lab);
  cv::Mat out;
  cv::cvtColor(lab, out, cv::COLOR_Lab2BGR);
  return out;
}

}  // namespace fwslam
