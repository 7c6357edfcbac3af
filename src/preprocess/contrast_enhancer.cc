#include "fwslam/preprocess/contrast_enhancer.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/edge_filter.hpp>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {

// Element-wise min / max / sqrt and broadcast (Splat, to the type of its first
// argument) of floats and of SIMD vectors, so the per-pixel gain is written
// once for both.
float Min(float a, float b) { return std::min(a, b); }
float Max(float a, float b) { return std::max(a, b); }
float Sqrt(float a) { return std::sqrt(a); }
float Splat(float /*like*/, float x) { return x; }
#if CV_SIMD
cv::v_float32 Min(const cv::v_float32& a, const cv::v_float32& b) { return cv::v_min(a, b); }
cv::v_float32 Max(const cv::v_float32& a, const cv::v_float32& b) { return cv::v_max(a, b); }
cv::v_float32 Sqrt(const cv::v_float32& a) { return cv::v_sqrt(a); }
cv::v_float32 Splat(const cv::v_float32& /*like*/, float x) { return cv::vx_setall_f32(x); }
#endif

}  // namespace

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

// Low-resolution coefficients of q = A L + B (see the header): L in [0, 1]
// units (the normalised guide L_NE of Eq. 12), A dimensionless, B grey levels.
void ContrastEnhancer::Coefficients(const cv::Mat& L, cv::Mat* A, cv::Mat* B) {
  const int s = config_.downscale;
  const int block = std::max(3, config_.block_size_px / s) | 1;
  cv::Mat& mean = scratch_.mean;
  cv::Mat& mean_sq = scratch_.mean_sq;
  cv::boxFilter(L, mean, CV_32F, cv::Size(block, block), cv::Point(-1, -1), true, cv::BORDER_REFLECT);  // Eq. 9
  cv::sqrBoxFilter(L, mean_sq, CV_32F, cv::Size(block, block), cv::Point(-1, -1), true, cv::BORDER_REFLECT);
  cv::Scalar global_mean, global_std;
  cv::meanStdDev(L, global_mean, global_std);
  const float reference =
      static_cast<float>(config_.gain * std::max(global_std[0], config_.min_reference_std / 255.0));
  const float min_local = static_cast<float>(config_.min_local_std / 255.0);
  const float beta = static_cast<float>(config_.beta);
  const float sigmas = static_cast<float>(config_.headroom_sigmas);
  const float eps = static_cast<float>(config_.guided_eps);
  const int radius = config_.guided_radius_px > 0 ? std::max(1, (config_.guided_radius_px + s / 2) / s) : 0;
  // Global lift of the block means toward mean_target (brightens dark frames
  // so their amplified detail has room below; 0 = Eq. 11 as printed).
  const float lift = static_cast<float>(config_.mean_lift * (config_.mean_target / 255.0 - global_mean[0]));
  cv::Mat& enhanced = scratch_.enhanced;
  enhanced.create(L.size(), CV_32F);
  A->create(L.size(), CV_32F);
  // Per low-resolution pixel (the same code for one float and for a SIMD
  // vector of them): L, u_B and the block mean of L^2 in, the Eq. 11 image and
  // A out.
  auto gain = [&](auto l, auto m, auto m2, auto* e, auto* a) {
    using V = std::decay_t<decltype(l)>;
    const V zero = Splat(l, 0.0f), one = Splat(l, 1.0f);
    const V variance = Max(zero, m2 - m * m);  // Eq. 10
    const V local_std = Max(Sqrt(variance), Splat(l, min_local));
    const V lifted = Min(Max(m + Splat(l, lift), zero), one);
    // Headroom: headroom_sigmas local stds, amplified, must stay in [0, 1].
    const V headroom = Min(lifted, one - lifted) / (Splat(l, sigmas) * local_std);
    const V alpha = Min(Max(Min(Splat(l, reference) / local_std, headroom), one), Splat(l, beta));  // Eq. 11 cutoff
    *e = Min(Max(lifted + alpha * (l - m), zero), one);                                               // Eq. 11
    // The guided filter's edge gate kappa = var / (var + eps) (Eq. 12) on the
    // block variance of the enhanced image: the share of the detail finer than
    // the low resolution that is kept (edges ~1, flat noise ~0).
    const V enhanced_variance = alpha * alpha * variance;
    *a = radius > 0 ? alpha * enhanced_variance / (enhanced_variance + Splat(l, eps)) : alpha;
  };
  for (int v = 0; v < L.rows; ++v) {
    const float* l = L.ptr<float>(v);
    const float* m = mean.ptr<float>(v);
    const float* m2 = mean_sq.ptr<float>(v);
    float* a = A->ptr<float>(v);
    float* e = enhanced.ptr<float>(v);
    int u = 0;
#if CV_SIMD
    for (; u + cv::v_float32::nlanes <= L.cols; u += cv::v_float32::nlanes) {
      cv::v_float32 e_u, a_u;
      gain(cv::vx_load(l + u), cv::vx_load(m + u), cv::vx_load(m2 + u), &e_u, &a_u);
      cv::v_store(e + u, e_u);
      cv::v_store(a + u, a_u);
    }
#endif
    for (; u < L.cols; ++u) gain(l[u], m[u], m2[u], e + u, a + u);
  }
  // Eq. 12 on the low-resolution image, self-guided.
  cv::Mat filtered = enhanced;
  if (radius > 0) {
    cv::ximgproc::guidedFilter(enhanced, enhanced, scratch_.filtered, radius, config_.guided_eps);
    filtered = scratch_.filtered;
  }
  // B so that q reproduces the filtered image at the low-resolution samples.
  cv::multiply(*A, L, *B);
  cv::subtract(filtered, *B, *B);
  *B *= 255.0;
}

// One output row: q = a L + b with a, b interpolated between two rows of the
// horizontally upsampled coefficients, rounded and saturated to 8 bits.
void ContrastEnhancer::AffineRow(const float* a0, const float* a1, const float* b0, const float* b1, float fy,
                                 const uchar* l, uchar* out, int width) {
  int u = 0;
#if CV_SIMD
  constexpr int kLanes = cv::v_float32::nlanes;
  const cv::v_float32 wy = cv::vx_setall_f32(fy);
  for (; u + 4 * kLanes <= width; u += 4 * kLanes) {
    cv::v_uint16 l16[2];
    cv::v_expand(cv::vx_load(l + u), l16[0], l16[1]);
    cv::v_int32 q[4];
    for (int k = 0; k < 4; ++k) {
      cv::v_uint32 l32[2];
      cv::v_expand(l16[k / 2], l32[0], l32[1]);
      const cv::v_float32 grey = cv::v_cvt_f32(cv::v_reinterpret_as_s32(l32[k % 2]));
      const int o = u + k * kLanes;
      const cv::v_float32 a_lo = cv::vx_load(a0 + o), b_lo = cv::vx_load(b0 + o);
      const cv::v_float32 a = cv::v_fma(wy, cv::vx_load(a1 + o) - a_lo, a_lo);
      const cv::v_float32 b = cv::v_fma(wy, cv::vx_load(b1 + o) - b_lo, b_lo);
      q[k] = cv::v_round(cv::v_fma(a, grey, b));
    }
    cv::v_store(out + u, cv::v_pack_u(cv::v_pack(q[0], q[1]), cv::v_pack(q[2], q[3])));
  }
#endif
  for (; u < width; ++u) {
    const float a = a0[u] + fy * (a1[u] - a0[u]), b = b0[u] + fy * (b1[u] - b0[u]);
    out[u] = cv::saturate_cast<uchar>(a * static_cast<float>(l[u]) + b);
  }
}

cv::Mat ContrastEnhancer::EnhanceGrey(const cv::Mat& grey) {
  cv::Mat out;
  EnhanceGrey(grey, &out);
  return out;
}

void ContrastEnhancer::EnhanceGrey(const cv::Mat& grey, cv::Mat* out) {
  if (grey.empty() || grey.type() != CV_8UC1) throw Error("ContrastEnhancer: expects a non-empty CV_8UC1 image");
  const int s = config_.downscale;
  Scratch& k = scratch_;
  cv::Mat small = grey;
  if (s > 1) {
    cv::resize(grey, k.small, cv::Size((grey.cols + s - 1) / s, (grey.rows + s - 1) / s), 0, 0, cv::INTER_AREA);
    small = k.small;
  }
  small.convertTo(k.L, CV_32F, 1.0 / 255.0);
  Coefficients(k.L, &k.A, &k.B);
  // Back to full resolution: INTER_LINEAR places the low-resolution samples at
  // the centres of the INTER_AREA cells; horizontally once per low-resolution
  // row here, vertically on the fly per output row.
  cv::resize(k.A, k.wide_a, cv::Size(grey.cols, k.A.rows), 0, 0, cv::INTER_LINEAR);
  cv::resize(k.B, k.wide_b, cv::Size(grey.cols, k.B.rows), 0, 0, cv::INTER_LINEAR);
  out->create(grey.size(), CV_8U);
  const int rows = k.A.rows;
  const float scale_y = static_cast<float>(rows) / static_cast<float>(grey.rows);
  for (int v = 0; v < grey.rows; ++v) {
    const float y = std::clamp((v + 0.5f) * scale_y - 0.5f, 0.0f, static_cast<float>(rows - 1));
    const int j = std::min(static_cast<int>(y), std::max(0, rows - 2));
    const int j1 = std::min(j + 1, rows - 1);
    AffineRow(k.wide_a.ptr<float>(j), k.wide_a.ptr<float>(j1), k.wide_b.ptr<float>(j), k.wide_b.ptr<float>(j1),
              y - j, grey.ptr<uchar>(v), out->ptr<uchar>(v), grey.cols);
  }
}

void ContrastEnhancer::EnhanceLab(cv::Mat* lab) {
  if (lab->empty() || lab->type() != CV_8UC3) throw Error("ContrastEnhancer: expects a CV_8UC3 Lab image");
  cv::Mat L;
  cv::extractChannel(*lab, L, 0);
  EnhanceGrey(L, &L);
  cv::insertChannel(L, *lab, 0);
}

cv::Mat ContrastEnhancer::EnhanceColour(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw Error("ContrastEnhancer: expects a CV_8UC3 BGR image");
  cv::Mat lab;
  cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
  EnhanceLab(&lab);
  cv::Mat out;
  cv::cvtColor(lab, out, cv::COLOR_Lab2BGR);
  return out;
}

}  // namespace fwslam
