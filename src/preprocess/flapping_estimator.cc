#include "fwslam/preprocess/flapping_estimator.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <opencv2/core.hpp>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {
// Fewest frames for a spectrum / a segmentation with any meaning.
constexpr size_t kMinSpectrumFrames = 8;
constexpr int kMinSegmentationFrames = 4;
constexpr size_t kMinCrossings = 3;  // Two full periods.
}  // namespace

void FlappingEstimatorConfig::Check() const {
  if (!(band_low_hz > 0 && band_high_hz > band_low_hz))
    throw Error("FlappingEstimatorConfig: need 0 < band_low_hz < band_high_hz");
  if (!(window_s > 0 && min_window_s > 0 && min_window_s <= window_s))
    throw Error("FlappingEstimatorConfig: need 0 < min_window_s <= window_s");
  if (!(min_amplitude_deg >= 0)) throw Error("FlappingEstimatorConfig: min_amplitude_deg must be >= 0");
  if (!(min_peak_ratio >= 1)) throw Error("FlappingEstimatorConfig: min_peak_ratio must be >= 1");
  if (!(cross_check_tolerance_hz > 0))
    throw Error("FlappingEstimatorConfig: cross_check_tolerance_hz must be positive");
  if (dft_size < 64) throw Error("FlappingEstimatorConfig: dft_size must be >= 64");
  if (!(hysteresis >= 0 && hysteresis < 1)) throw Error("FlappingEstimatorConfig: hysteresis must be in [0, 1)");
}

FlappingEstimator::FlappingEstimator(const FlappingEstimatorConfig& config, double fps)
    : config_(config), fps_(fps) {
  config_.Check();
  if (!(fps > 0)) throw Error("FlappingEstimator: fps must be positive");
  window_frames_ = static_cast<size_t>(std::lround(config_.window_s * fps_));
}

void FlappingEstimator::PushRotation(const Vec3& rotation_rad) {
  rotations_.push_back(rotation_rad);
  while (rotations_.size() > window_frames_) rotations_.pop_front();
}

void FlappingEstimator::PushAcceleration(const Vec2& acceleration_px) {
  accelerations_.push_back(acceleration_px);
  while (accelerations_.size() > window_frames_) accelerations_.pop_front();
}

double FlappingEstimator::SpectralPeak(double* amplitude_deg, double* peak_ratio) const {
  const int n = static_cast<int>(rotations_.size());
  const int size = std::max(config_.dft_size, cv::getOptimalDFTSize(n));
  Vec3 mean = Vec3::Zero();
  for (const Vec3& w : rotations_) mean += w;
  mean /= n;
  // Hann-windowed, mean-removed rotation rate, one DFT per axis; the powers add
  // so the estimate does not depend on which axis the flapping rotates about.
  std::vector<double> power(size / 2 + 1, 0.0);
  double window_sum = 0.0;
  for (int i = 0; i < n; ++i) window_sum += 0.5 - 0.5 * std::cos(2.0 * CV_PI * i / (n - 1));
  for (int axis = 0; axis < 3; ++axis) {
    cv::Mat signal = cv::Mat::zeros(1, size, CV_64F);
    for (int i = 0; i < n; ++i) {
      const double hann = 0.5 - 0.5 * std::cos(2.0 * CV_PI * i / (n - 1));
      signal.at<double>(0, i) = hann * (rotations_[i][axis] - mean[axis]);
    }
    cv::Mat spectrum;
    cv::dft(signal, spectrum, cv::DFT_COMPLEX_OUTPUT);
    for (int k = 0; k <= size / 2; ++k) {
      const cv::Vec2d c = spectrum.at<cv::Vec2d>(0, k);
      power[k] += c[0] * c[0] + c[1] * c[1];
    }
  }
  const double bin_hz = fps_ / size;
  const int k_low = std::max(1, static_cast<int>(std::ceil(config_.band_low_hz / bin_hz)));
  const int k_high = std::min(size / 2 - 1, static_cast<int>(std::floor(config_.band_high_hz / bin_hz)));
  if (k_high <= k_low) return 0.0;
  int k_peak = k_low;
  std::vector<double> band;
  for (int k = k_low; k <= k_high; ++k) {
    band.push_back(power[k]);
    if (power[k] > power[k_peak]) k_peak = k;
  }
  std::nth_element(band.begin(), band.begin() + band.size() / 2, band.end());
  const double median = band[band.size() / 2];
  *peak_ratio = median > 0 ? power[k_peak] / median : 0.0;
  // Parabolic interpolation of the peak on the log power (exact for a Gaussian lobe).
  double offset = 0.0;
  if (k_peak > 0 && k_peak < size / 2 && power[k_peak - 1] > 0 && power[k_peak + 1] > 0) {
    const double a = std::log(power[k_peak - 1]), b = std::log(power[k_peak]),
                 c = std::log(power[k_peak + 1]);
    const double denominator = a - 2.0 * b + c;
    if (denominator < 0) offset = std::clamp(0.5 * (a - c) / denominator, -0.5, 0.5);
  }
  const double frequency = (k_peak + offset) * bin_hz;
  // Amplitude of the rate oscillation (rad/frame) from the windowed DFT peak,
  // then of the angle: a sinusoid of angle A at f has rate A*2*pi*f/fps per frame.
  const double rate_amplitude = 2.0 * std::sqrt(power[k_peak]) / window_sum;
  const double angle = rate_amplitude / (2.0 * std::sin(CV_PI * frequency / fps_));
  *amplitude_deg = angle * 180.0 / CV_PI;
  return frequency;
}

double FlappingEstimator::SegmentationFrequency() const {
  const int n = static_cast<int>(accelerations_.size());
  if (n < kMinSegmentationFrames) return 0.0;
  // Dominant direction: principal axis of the acceleration vectors.
  Vec2 mean = Vec2::Zero();
  for (const Vec2& a : accelerations_) mean += a;
  mean /= n;
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (const Vec2& a : accelerations_) covariance += (a - mean) * (a - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance);
  const Vec2 axis = solver.eigenvectors().col(1);
  std::vector<double> s(n);
  double variance = 0.0;
  for (int i = 0; i < n; ++i) {
    s[i] = (accelerations_[i] - mean).dot(axis);
    variance += s[i] * s[i];
  }
  const double threshold = config_.hysteresis * std::sqrt(variance / n);
  // Upward zero crossings, each armed by a dip below -threshold (hysteresis
  // against noise); crossing times interpolated linearly between samples.
  std::vector<double> crossings;
  bool armed = false;
  for (int i = 1; i < n; ++i) {
    if (s[i - 1] < -threshold) armed = true;
    if (armed && s[i - 1] < 0 && s[i] >= 0) {
      crossings.push_back(i - 1 + s[i - 1] / (s[i - 1] - s[i]));
      armed = false;
    }
  }
  if (crossings.size() < kMinCrossings) return 0.0;
  const double period_frames = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  return fps_ / period_frames;
}

FlappingEstimate FlappingEstimator::Estimate() const {
  FlappingEstimate estimate;
  const size_t min_frames = static_cast<size_t>(std::lround(config_.min_window_s * fps_));
  if (rotations_.size() < std::max(min_frames, kMinSpectrumFrames)) return estimate;
  estimate.ready = true;
  double peak_ratio = 0.0;
  estimate.spectral_hz = SpectralPeak(&estimate.amplitude_deg, &peak_ratio);
  estimate.segmentation_hz = SegmentationFrequency();
  estimate.cross_check_ok = estimate.segmentation_hz > 0 &&
      std::abs(estimate.segmentation_hz - estimate.spectral_hz) <= config_.cross_check_tolerance_hz;
  estimate.flapping = estimate.spectral_hz > 0 && estimate.amplitude_deg >= config_.min_amplitude_deg &&
                      peak_ratio >= config_.min_peak_ratio;
  if (!estimate.flapping) return estimate;
  // Segmentation (the paper's estimator) when the spectrum confirms it; the
  // spectral peak otherwise, which noise disturbs less.
  estimate.frequency_hz = estimate.cross_check_ok ? estimate.segmentation_hz : estimate.spectral_hz;
  return estimate;
}

}  // namespace fwslam
