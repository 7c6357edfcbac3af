#include "synthetic_rotation.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace fwslam {
namespace testing {

namespace {
constexpr double kDeg = CV_PI / 180.0;

Mat3 Rx(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
Mat3 Ry(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
Mat3 Rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
}  // namespace

PinholeRadTanCamera TestCamera(int width, int height) {
  const double f = 0.78 * width;
  PinholeIntrinsics intrinsics{f, f, width / 2.0 - 0.5 + 3.0, height / 2.0 - 0.5 - 2.0};
  PinholeRadTanCamera::Distortion distortion{-0.12, 0.04, 0.0008, -0.0005, 0.0};
  return PinholeRadTanCamera(intrinsics, distortion, width, height);
}

cv::Mat MakeTexture(cv::Size size, int seed) {
  cv::RNG rng(seed);
  cv::Mat texture(size, CV_8U, cv::Scalar(110));
  const int area = size.width * size.height;
  for (int scale = 0; scale < 3; ++scale) {
    const int extent = 60 >> (scale * 1);
    const int count = area / (extent * extent) * 2;
    for (int i = 0; i < count; ++i) {
      const cv::Point c(rng.uniform(0, size.width), rng.uniform(0, size.height));
      const int grey = rng.uniform(20, 235);
      if (rng.uniform(0, 2) == 0) {
        const cv::Point d(rng.uniform(extent / 3, extent + 1), rng.uniform(extent / 3, extent + 1));
        cv::rectangle(texture, c, c + d, cv::Scalar(grey), cv::FILLED);
      } else {
        cv::circle(texture, c, rng.uniform(extent / 4, extent / 2 + 1), cv::Scalar(grey), cv::FILLED,
                   cv::LINE_AA);
      }
    }
  }
  cv::GaussianBlur(texture, texture, cv::Size(3, 3), 0.8);
  return texture;
}

JitterSequence MakeJitterSequence(const CameraModel& camera, const JitterSpec& spec) {
  JitterSequence seq;
  // Reference camera: same focal, wide enough for the jitter and the turn.
  const double f = camera.Intrinsics().fx;
  const cv::Size pano(static_cast<int>(camera.width * 2.2), static_cast<int>(camera.height * 2.2));
  seq.reference = PinholeIntrinsics{f, f, pano.width / 2.0, pano.height / 2.0};
  seq.panorama = MakeTexture(pano, spec.seed);

  std::vector<Vec3> rays(static_cast<size_t>(camera.width) * camera.height);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) rays[v * camera.width + u] = camera.Unproject(Vec2(u, v));

  cv::RNG rng(spec.seed + 1);
  const int frames = static_cast<int>(std::lround(spec.seconds * spec.fps));
  const double yaw0 = -spec.yaw_rate_deg_s * spec.seconds / 2.0 * kDeg;
  double phase = 0.0;
  const double vib_phase = rng.uniform(0.0, 2 * CV_PI);
  cv::Mat map_x(camera.height, camera.width, CV_32F), map_y(camera.height, camera.width, CV_32F);
  for (int i = 0; i < frames; ++i) {
    const double t = i / spec.fps;
    const double hz = spec.flap_hz > 0 ? spec.flap_hz + spec.flap_drift_hz * std::sin(2 * CV_PI * t / 5.0) : 0.0;
    const double pitch_jitter = spec.flap_hz > 0 ? spec.pitch_amplitude_deg * kDeg * std::sin(phase) : 0.0;
    const double roll_jitter = spec.flap_hz > 0 ? spec.roll_amplitude_deg * kDeg * std::sin(phase + 0.7) : 0.0;
    const double vibration = spec.vibration_amplitude_deg * kDeg *
                             std::sin(2 * CV_PI * spec.vibration_hz * t + vib_phase);
    phase += 2 * CV_PI * hz / spec.fps;
    // Base: slow yaw turn with a slight constant downward pitch.
    const Mat3 smooth = Ry(yaw0 + spec.yaw_rate_deg_s * kDeg * t) * Rx(-4.0 * kDeg);
    const Mat3 jitter = Rx(pitch_jitter + vibration) * Rz(roll_jitter) * Ry(0.5 * vibration);
    seq.times.push_back(t);
    seq.flap_hz.push_back(hz);
    seq.R_w_c_smooth.push_back(smooth);
    seq.R_w_c.push_back(smooth * jitter);
    const Mat3 H = seq.reference.K() * seq.R_w_c.back();
    for (int v = 0; v < camera.height; ++v) {
      float* mx = map_x.ptr<float>(v);
      float* my = map_y.ptr<float>(v);
      for (int u = 0; u < camera.width; ++u) {
        const Vec3 p = H * rays[v * camera.width + u];
        mx[u] = static_cast<float>(p.x() / p.z());
        my[u] = static_cast<float>(p.y() / p.z());
      }
    }
    cv::Mat image;
    cv::remap(seq.panorama, image, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REFLECT);
    if (spec.noise_sigma > 0) {
      cv::Mat noise(image.size(), CV_16S);
      rng.fill(noise, cv::RNG::NORMAL, 0, spec.noise_sigma);
      cv::Mat noisy;
      image.convertTo(noisy, CV_16S);
      noisy += noise;
      noisy.convertTo(image, CV_8U);
    }
    seq.images.push_back(image);
  }
  return seq;
}

double AngleDeg(const Mat3& A, const Mat3& B) { return LogSO3(A.transpose() * B).norm() / kDeg; }

double MeanInterFramePsnr(const std::vector<cv::Mat>& frames, double crop_fraction) {
  double sum = 0.0;
  int count = 0;
  for (size_t i = 1; i < frames.size(); ++i) {
    const cv::Size s = frames[i].size();
    const cv::Rect crop(static_cast<int>(s.width * (1 - crop_fraction) / 2),
                        static_cast<int>(s.height * (1 - crop_fraction) / 2),
                        static_cast<int>(s.width * crop_fraction), static_cast<int>(s.height * crop_fraction));
    sum += cv::PSNR(frames[i - 1](crop), frames[i](crop));
    ++count;
  }
  return count > 0 ? sum / count : 0.0;
}

}  // namespace testing
}  // namespace fwslam
