#include "fwslam/preprocess/contrast_enhancer.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"

namespace fwslam {

void ContrastEnhancerConfig::Check() const {
  if (block_size_px < 3) throw Error("ContrastEnhancerConfig: block_size_px must be >= 3");
  if (downscale < 1) throw Error("ContrastEnhancerConfig: downscale must be >= 1");
  if (block_size_px < 2 * downscale)
    throw Error("ContrastEnhancerConfig: block_size_px must be at least twice downscale");
  if (!(gain > 0)) throw Error("ContrastEnhancerConfig: gain must be positive");
  if (!(beta >= 1)) throw Error("ContrastEnhancerConfig: beta must be >= 1");
  if (!(min_reference_std >= 0)) throw Error("ContrastEnhancerConfig: min_reference_std must be >= 0");
  if (!(min_local_std > 0)) throw Error("ContrastEnhancerConfig: min_local_std must be positive");
  if (!(headroom_sigmas > 0)) throw Error("ContrastEnhancerConfig: headroom_sigmas must be positive");
  if (!(mean_target >= 0 && mean_target <= 255)) throw Error("ContrastEnhancerConfig: mean_target must be in [0, 255]");
  if (!(mean_lift >= 0 && mean_lift <= 1)) throw Error("ContrastEnhancerConfig: mean_lift must be in [0, 1]");
  if (guided_radius_px < 0) throw Error("ContrastEnhancerConfig: guided_radius_px must be >= 0");
  if (!(guided_eps > 0)) throw Error("ContrastEnhancerConfig: guided_eps must be positive");
}

ContrastEnhancer::ContrastEnhancer(const ContrastEnhancerConfig& config) : config_(config) {
  config_.Check();
}

void ContrastEnhancer::GuidedCoefficients(const cv::Mat& image, int radius, double eps, cv::Mat* kappa_mean,
                                          cv::Mat* nu_mean) {
  const cv::Size window(2 * radius + 1, 2 * radius + 1);
  cv::Mat mean, mean_sq;
  cv::boxFilter(image, mean, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  cv::sqrBoxFilter(image, mean_sq, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  cv::Mat kappa(image.size(), CV_32F), nu(image.size(), CV_32F);
  const float e = static_cast<float>(eps);
  for (int v = 0; v < image.rows; ++v) {
    const float* m = mean.ptr<float>(v);
    const float* m2 = mean_sq.ptr<float>(v);
    float* k = kappa.ptr<float>(v);
    float* n = nu.ptr<float>(v);
    for (int u = 0; u < image.cols; ++u) {
      const float variance = std::max(0.0f, m2[u] - m[u] * m[u]);
      k[u] = variance / (variance + e);  // Self-guided: covariance = variance.
      n[u] = m[u] - k[u] * m[u];
    }
  }
  cv::boxFilter(kappa, *kappa_mean, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  cv::boxFilter(nu, *nu_mean, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
}

cv::Mat ContrastEnhancer::EnhanceGrey(const cv::Mat& grey) const {
  if (grey.empty() || grey.type() != CV_8UC1) throw Error("ContrastEnhancer: expects a non-empty CV_8UC1 image");
  const int s = config_.downscale;
  cv::Mat small;
  if (s > 1) {
    cv::resize(grey, small, cv::Size((grey.cols + s - 1) / s, (grey.rows + s - 1) / s), 0, 0, cv::INTER_AREA);
  } else {
    small = grey;
  }
  // Work in [0, 1] units (the normalised guide L_NE of Eq. 12).
  cv::Mat L;
  small.convertTo(L, CV_32F, 1.0 / 255.0);
  const int block = std::max(3, config_.block_size_px / s) | 1;
  cv::Mat mean, mean_sq;
  cv::boxFilter(L, mean, CV_32F, cv::Size(block, block), cv::Point(-1, -1), true, cv::BORDER_REFLECT);  // Eq. 9
  cv::sqrBoxFilter(L, mean_sq, CV_32F, cv::Size(block, block), cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  cv::Scalar global_mean, global_std;
  cv::meanStdDev(L, global_mean, global_std);
  const float reference =
      static_cast<float>(config_.gain * std::max(global_std[0], config_.min_reference_std / 255.0));
  const float min_local = static_cast<float>(config_.min_local_std / 255.0);
  const float beta = static_cast<float>(config_.beta);
  const float sigmas = static_cast<float>(config_.headroom_sigmas);
  // Global lift of the block means toward mean_target (brightens dark frames
  // so their amplified detail has room below; 0 = Eq. 11 as printed).
  const float lift = static_cast<float>(config_.mean_lift * (config_.mean_target / 255.0 - global_mean[0]));
  cv::Mat alpha(L.size(), CV_32F), lifted(L.size(), CV_32F), enhanced(L.size(), CV_32F);
  for (int v = 0; v < L.rows; ++v) {
    const float* l = L.ptr<float>(v);
    const float* m = mean.ptr<float>(v);
    const float* m2 = mean_sq.ptr<float>(v);
    float* a = alpha.ptr<float>(v);
    float* ml = lifted.ptr<float>(v);
    float* e = enhanced.ptr<float>(v);
    for (int u = 0; u < L.cols; ++u) {
      const float variance = std::max(0.0f, m2[u] - m[u] * m[u]);  // Eq. 10
      const float local_std = std::max(std::sqrt(variance), min_local);
      ml[u] = std::clamp(m[u] + lift, 0.0f, 1.0f);
      // Headroom: headroom_sigmas local stds, amplified, must stay in [0, 1].
      const float headroom = std::min(ml[u], 1.0f - ml[u]) / (sigmas * local_std);
      a[u] = std::clamp(std::min(reference / local_std, headroom), 1.0f, beta);  // Eq. 11 cutoff
      e[u] = std::clamp(ml[u] + a[u] * (l[u] - m[u]), 0.0f, 1.0f);                // Eq. 11
    }
  }
  // Affine coefficients A, B of q = A L + B (see the header).
  cv::Mat A(L.size(), CV_32F), B(L.size(), CV_32F);
  const int radius = config_.guided_radius_px > 0 ? std::max(1, (config_.guided_radius_px + s / 2) / s) : 0;
  cv::Mat kappa, nu;
  if (radius > 0) GuidedCoefficients(enhanced, radius, config_.guided_eps, &kappa, &nu);
  for (int v = 0; v < L.rows; ++v) {
    const float* m = mean.ptr<float>(v);
    const float* ml = lifted.ptr<float>(v);
    const float* a = alpha.ptr<float>(v);
    const float* k = radius > 0 ? kappa.ptr<float>(v) : nullptr;
    const float* n = radius > 0 ? nu.ptr<float>(v) : nullptr;
    float* pa = A.ptr<float>(v);
    float* pb = B.ptr<float>(v);
    for (int u = 0; u < L.cols; ++u) {
      const float kk = k ? k[u] : 1.0f, nn = n ? n[u] : 0.0f;
      // In grey levels: q = A * L_8bit + B_8bit.
      pa[u] = kk * a[u];
      pb[u] = 255.0f * (kk * (ml[u] - a[u] * m[u]) + nn);
    }
  }
  // q = A L + B at full resolution, A and B interpolated bilinearly on the
  // fly (the centres of the INTER_AREA cells: low-res coordinate (u + 0.5)/s - 0.5).
  cv::Mat out(grey.size(), CV_8U);
  const int cols = L.cols;
  std::vector<float> row_a(grey.cols), row_b(grey.cols), mix_a(cols), mix_b(cols);
  std::vector<int> column(grey.cols);
  std::vector<float> column_frac(grey.cols);
  for (int u = 0; u < grey.cols; ++u) {
    const float x = std::clamp((u + 0.5f) / s - 0.5f, 0.0f, static_cast<float>(cols - 1));
    column[u] = std::min(static_cast<int>(x), std::max(0, cols - 2));
    column_frac[u] = cols > 1 ? x - column[u] : 0.0f;
  }
  for (int v = 0; v < grey.rows; ++v) {
    const float y = std::clamp((v + 0.5f) / s - 0.5f, 0.0f, static_cast<float>(L.rows - 1));
    const int j = std::min(static_cast<int>(y), std::max(0, L.rows - 2));
    const int j1 = std::min(j + 1, L.rows - 1);
    const float fy = y - j;
    const float* a0 = A.ptr<float>(j);
    const float* a1 = A.ptr<float>(j1);
    const float* b0 = B.ptr<float>(j);
    const float* b1 = B.ptr<float>(j1);
    for (int i = 0; i < cols; ++i) {
      mix_a[i] = a0[i] + fy * (a1[i] - a0[i]);
      mix_b[i] = b0[i] + fy * (b1[i] - b0[i]);
    }
    for (int u = 0; u < grey.cols; ++u) {
      const int i = column[u];
      const int i1 = std::min(i + 1, cols - 1);
      const float fx = column_frac[u];
      row_a[u] = mix_a[i] + fx * (mix_a[i1] - mix_a[i]);
      row_b[u] = mix_b[i] + fx * (mix_b[i1] - mix_b[i]);
    }
    const uchar* l = grey.ptr<uchar>(v);
    uchar* o = out.ptr<uchar>(v);
    for (int u = 0; u < grey.cols; ++u) {
      const float q = row_a[u] * static_cast<float>(l[u]) + row_b[u] + 0.5f;
      o[u] = static_cast<uchar>(std::min(std::max(q, 0.0f), 255.0f));
    }
  }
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
