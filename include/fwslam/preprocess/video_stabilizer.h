#pragma once
// Online FFT video stabilizer for flapping-wing video (paper Sec. III.B,
// Eqs. 1-8), working in rotation space:
//   1. Farneback dense flow (Eqs. 1-2) on a downscaled grey image; d(t), the
//      mean flow magnitude (Eq. 3);
//   2. a robust fit of the flow, sampled on a grid, to the rotation of a
//      rotating pinhole camera; integrated to the measured orientation path;
//   3. a(t) (Eq. 5) from grid points chained through two flows, and the
//      flapping frequency (FlappingEstimator);
//   4. the path over a sliding window filtered in the frequency domain at
//      f_c = flapping frequency (Eqs. 6-8 and the one-period mean; PathFilter),
//      after the flapping harmonics, fitted locally, are taken out of it
//      (FlappingHarmonics: the filter alone leaves 6-12 % of the jitter at the
//      window's end and under a drifting frequency);
//   5. compensation as a pure rotation of a virtual camera: one remap that
//      undistorts and applies K R K^-1 (VirtualCameraWarper).
//
// Push-style and online with a look-ahead: frame t is returned when frame
// t + lookahead_frames has been pushed; Flush() returns the rest at the end.
//
// Frame convention of the output: the stabilized image is the undistorted
// pinhole image (the real camera's intrinsics, no distortion) of a virtual
// camera at the real camera's centre, rotated by R_virtual_real:
//   p_virtual = R_virtual_real * p_real,
// so a pose estimated on stabilized frames gives the real camera's pose as
//   T_w_real = T_w_virtual * T_virtual_real,  T_virtual_real = [R_virtual_real | 0].

#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/timer.h"
#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_model.h"
#include "fwslam/preprocess/flapping_estimator.h"
#include "fwslam/preprocess/flapping_harmonics.h"
#include "fwslam/preprocess/rotation_fit.h"
#include "fwslam/preprocess/virtual_camera_warper.h"

namespace fwslam {

struct StabilizerConfig {
  int flow_width_px = 160;          ///< Width of the downscaled grey image the flow runs on, pixels
                                    ///< (160: same accuracy as 320 on the fixtures at a quarter of the cost).
  // Farneback parameters (cv::calcOpticalFlowFarneback), at the flow resolution.
  double flow_pyramid_scale = 0.5;  ///< Scale between pyramid levels.
  bool flow_normalize_exposure = true; ///< Normalise each flow image's mean and std (exposure changes).
  bool flow_global_init = true;     ///< Start Farneback from a phase-correlation global shift.
  int flow_levels = 2;              ///< Pyramid levels (after the global initialisation).
  int flow_window_px = 15;          ///< Averaging window, pixels.
  int flow_iterations = 2;          ///< Iterations per level (2 and 3 give the same fixture accuracy).
  int flow_poly_n = 5;              ///< Polynomial expansion neighbourhood, pixels.
  double flow_poly_sigma = 1.1;     ///< Gaussian sigma of the polynomial expansion.
  int grid_cols = 24;               ///< Flow samples across (rotation fit and a(t)).
  int grid_rows = 14;               ///< Flow samples down.
  double min_texture = 2.0;         ///< Samples need this RMS gradient along their weakest direction
                                    ///< (grey levels/pixel at flow resolution, exposure-normalised).
  double grid_margin = 0.05;        ///< Samples kept this fraction of the size away from the border.
  int lookahead_frames = 3;         ///< Frames of delay; 0 = causal. Half a flapping period suffices.
  double path_window_s = 2.0;       ///< Sliding window of the path filter, seconds.
  double cutoff_override_hz = 0.0;  ///< > 0: use as f_c instead of the flapping estimate, Hz.
  double no_flapping_cutoff_hz = 12.0; ///< f_c when no flapping is detected (no period mean), Hz.
  double warmup_cutoff_hz = 4.0;    ///< f_c before the estimator has enough signal: below any
                                    ///< flapping, harmless on a smooth path, Hz.
  double max_correction_deg = 10.0; ///< Correction rotations are clamped to this angle, degrees.
  RotationFitConfig fit;
  FlappingEstimatorConfig flapping;
  FlappingHarmonicsConfig harmonics;
  VirtualCameraWarperConfig warp;
  void Check() const;
};

/// Per-frame diagnostics (the paper's signals and what the filter did).
struct StabilizerDiagnostics {
  double displacement_px = 0.0;      ///< d(t), Eq. 3: mean flow magnitude t-1 -> t, full-res pixels.
  double acceleration_px = 0.0;      ///< a(t), Eq. 5, full-res pixels/frame^2 (0 unless frame t+1 was seen).
  Vec2 mean_acceleration_px = Vec2::Zero(); ///< Mean second-difference vector (signed a(t)), pixels.
  FlappingEstimate flapping;         ///< Estimate when the frame was output.
  double cutoff_hz = 0.0;            ///< f_c used for this frame.
  Vec3 correction_rad = Vec3::Zero();///< Axis-angle of R_virtual_real, radians.
  double fit_rms_px = 0.0;           ///< Rotation fit residual, pixels.
  double fit_inlier_fraction = 0.0;
  /// The REAL camera's rotation from the previous frame to this one, from the
  /// robust flow fit (p_cur = R_cur_prev * p_prev for a point in camera
  /// coordinates); identity for the first frame or a failed fit. A rotation
  /// prior for the tracker. Translation-induced flow biases it: 0.2 deg RMS
  /// error for 3.2 deg RMS rotations on the 8 m/s, 25 m fixtures.
  Mat3 R_cur_prev = Mat3::Identity();
  bool rotation_valid = false;       ///< R_cur_prev comes from a successful fit.
};

struct StabilizedFrame {
  int index = 0;                     ///< 0-based frame number in push order.
  double timestamp = 0.0;            ///< Seconds, as pushed.
  cv::Mat image;                     ///< Stabilized, undistorted; same type as the input.
  cv::Mat mask;                      ///< CV_8U, 255 where the image has valid pixels.
  Mat3 R_virtual_real = Mat3::Identity(); ///< See the frame convention above.
  StabilizerDiagnostics diagnostics;
  StageTimes times;                  ///< flow, fit, fft, remap (ms).
};

class VideoStabilizer {
 public:
  VideoStabilizer(const StabilizerConfig& config, const CameraModel& camera, double fps);

  /// Pushes the next frame (CV_8UC1 or CV_8UC3, the camera's size); returns
  /// the frame lookahead_frames earlier once it is ready. Throws Error on an
  /// empty image, a size change or an unsupported type.
  std::optional<StabilizedFrame> Push(double timestamp, const cv::Mat& image);
  /// Returns the frames still held back, in order.
  std::vector<StabilizedFrame> Flush();

  const StabilizerConfig& Config() const { return config_; }

 private:
  struct Pending {
    int index = 0;
    double timestamp = 0.0;
    cv::Mat image;
    StabilizerDiagnostics diagnostics;
    StageTimes times;
  };

  void MeasureMotion(const cv::Mat& grey, Pending* frame);
  StabilizedFrame Output(Pending frame);
  const Mat3& OrientationOf(int index) const;

  StabilizerConfig config_;
  std::unique_ptr<CameraModel> camera_;
  double fps_;
  VirtualCameraWarper warper_;
  FlappingEstimator estimator_;
  double flow_scale_ = 1.0;               ///< Flow resolution / full resolution.
  cv::Size flow_size_;
  cv::Mat hann_;                          ///< Window of the phase correlation.
  std::vector<cv::Point2f> grid_;         ///< Sample points at flow resolution.
  std::vector<Vec3> grid_rays_;           ///< Their undistorted rays.
  cv::Mat previous_small_;
  std::vector<cv::Point2f> tracked_;      ///< grid_ one frame later (through the last flow).
  std::vector<bool> tracked_valid_;
  bool have_tracked_ = false;
  std::deque<Pending> pending_;
  std::deque<Mat3> orientations_;         ///< R_c_w measured (w = first camera), oldest first.
  int first_orientation_index_ = 0;
  int next_index_ = 0;
};

}  // namespace fwslam
