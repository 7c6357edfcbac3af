#pragma once
// Renders the synthetic scene as the flapping-wing camera sees it. At the
// mid-exposure pose an undistorted pinhole "canvas" (wider than the image, so
// it covers the distorted field of view) is drawn: the ground by
// cv::warpPerspective from the mip level matching each pixel's footprint (two
// levels blended, so nothing aliases), then the objects' faces far to near.
// Motion blur averages sub-exposure views (the canvas moved by the homography
// the ground plane induces between the mid and each sub-exposure pose); then
// ONE cv::remap with a precomputed map applies the lens distortion. Exposure
// gain, vignetting and seeded sensor noise come last.

#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/geometry/camera_model.h"
#include "fwslam/synth/synth_options.h"
#include "fwslam/synth/synth_scene.h"
#include "fwslam/synth/synth_trajectory.h"

namespace fwslam {

/// The camera the options describe: fx = fy = focal_ratio * width, principal
/// point at the image centre, the options' distortion.
PinholeRadTanCamera MakeSynthCamera(const SynthOptions& options);

/// All rendering calls are const and keep no state, so one renderer may be
/// shared by several threads rendering different frames.
class SynthRenderer {
 public:
  /// Checks the options and builds camera, trajectory and scene.
  explicit SynthRenderer(const SynthOptions& options);

  const SynthOptions& Options() const { return options_; }
  const PinholeRadTanCamera& Camera() const { return camera_; }
  const SynthTrajectory& Trajectory() const { return trajectory_; }
  const SynthScene& Scene() const { return *scene_; }
  int NumFrames() const { return options_.NumFrames(); }
  /// Timestamp of frame `index` (the middle of its exposure), s.
  double FrameTime(int index) const { return index / options_.fps; }

  /// Frame `index` as written to images/: distorted BGR (CV_8UC3) with motion
  /// blur, illumination, vignetting and sensor noise. `subexposures` (optional)
  /// receives the number of renders averaged.
  cv::Mat RenderFrame(int index, int* subexposures = nullptr) const;
  /// A noise-free, blur-free distorted BGR image from pose T_w_c at time t
  /// (t moves the cloud shadows), exposure gain 1, no vignetting.
  cv::Mat RenderView(const SE3& T_w_c, double t) const;
  /// Exposure gain of the illumination model at time t (1 for "none").
  double ExposureGain(double t) const;
  /// Camera auto-exposure gain at time t: follows 1 / ExposureGain with the
  /// first-order lag auto_exposure_tau_s, capped at auto_exposure_max_gain
  /// (1 when auto_exposure_tau_s is 0). Multiplies signal and sensor noise.
  double AutoExposureGain(double t) const;

  /// The undistorted pinhole canvas: intrinsics, size, and a render into it.
  const PinholeIntrinsics& CanvasIntrinsics() const { return canvas_; }
  cv::Size CanvasSize() const { return canvas_size_; }
  void RenderCanvas(const SE3& T_w_c, double t, cv::Mat* canvas_bgr) const;

 private:
  struct GroundMaps;
  void ComputeGroundMaps(const SE3& T_w_c, double t, GroundMaps* maps) const;
  void DrawGround(const SE3& T_w_c, const GroundMaps& maps, cv::Mat* canvas) const;
  void DrawObjects(const SE3& T_w_c, double t, cv::Mat* canvas) const;
  int SubexposureCount(double t) const;
  /// Homography taking a canvas pixel of camera b to the canvas pixel of
  /// camera a that sees the same ground (z = 0) point.
  Mat3 GroundHomography(const SE3& T_w_a, const SE3& T_w_b) const;
  cv::Mat Distort(const cv::Mat& canvas_f32) const;

  SynthOptions options_;
  PinholeRadTanCamera camera_;
  SynthTrajectory trajectory_;
  std::unique_ptr<SynthScene> scene_;
  PinholeIntrinsics canvas_;
  cv::Size canvas_size_;
  cv::Mat distort_map1_, distort_map2_;  // Fixed-point remap maps: image pixel -> canvas pixel.
  cv::Mat vignette_;                     // CV_32F, image size.
  // Illumination: exposure jumps (time s, relative gain change) and phases.
  std::vector<std::pair<double, double>> exposure_jumps_;
  double illumination_phase_ = 0;
};

}  // namespace fwslam
