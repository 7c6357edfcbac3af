#pragma once
// Synthetic test data for the preprocessing tests: a procedural texture on a
// plane at infinity (a "panorama" seen by a reference pinhole camera) viewed by
// a purely rotating camera with lens distortion, whose orientation carries a
// known flapping jitter. Fixed seeds; no fw_synth needed.

#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_model.h"

namespace fwslam {
namespace testing {

/// 640x360 camera with moderate radial-tangential distortion.
PinholeRadTanCamera TestCamera(int width = 640, int height = 360);

/// Procedural texture with corners at several scales (rectangles, discs, noise).
cv::Mat MakeTexture(cv::Size size, int seed);

struct JitterSpec {
  double fps = 30.0;
  double seconds = 8.0;
  double flap_hz = 8.0;            ///< 0 = no flapping.
  double flap_drift_hz = 0.2;      ///< Slow sinusoidal drift of the flapping frequency.
  double pitch_amplitude_deg = 3.0;
  double roll_amplitude_deg = 0.6;
  double vibration_hz = 47.0;      ///< Motor vibration (aliased at 30 fps).
  double vibration_amplitude_deg = 0.1;
  double yaw_rate_deg_s = 1.5;     ///< Smooth base turn.
  double noise_sigma = 2.0;        ///< Sensor noise, grey levels.
  int seed = 7;
};

struct JitterSequence {
  std::vector<double> times;
  std::vector<Mat3> R_w_c;          ///< True orientation (camera to world).
  std::vector<Mat3> R_w_c_smooth;   ///< The base path without jitter.
  std::vector<double> flap_hz;      ///< True flapping frequency per frame (0 = none).
  std::vector<cv::Mat> images;      ///< Grey CV_8U, distorted by the camera's lens.
  cv::Mat panorama;                 ///< The texture, seen by the reference camera.
  PinholeIntrinsics reference;      ///< Reference pinhole of the panorama (world = its frame).
};

JitterSequence MakeJitterSequence(const CameraModel& camera, const JitterSpec& spec);

/// Geodesic angle between two rotations, degrees.
double AngleDeg(const Mat3& A, const Mat3& B);

/// Mean inter-frame PSNR over a central crop (fraction of the size kept).
double MeanInterFramePsnr(const std::vector<cv::Mat>& frames, double crop_fraction);

}  // namespace testing
}  // namespace fwslam
