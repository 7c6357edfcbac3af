#pragma once
// What a run's report (report.html, scripts/report.py) needs from the
// front-end that only the running application sees: per frame, the
// stabilizer's correction and the camera's inter-frame rotation before and
// after stabilization; on sampled frame pairs, the inter-frame PSNR before
// (the input, plainly undistorted, as fw_stabilize measures it) and after;
// and a few frames kept raw and as the front-end made them. mono_fw feeds it
// from its frame loop and System's preprocessed-frame observer (both in the
// caller's thread); stats.json and the report's frame pairs are written from it.

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_model.h"
#include "fwslam/preprocess/preprocessor.h"

namespace fwslam {

/// One frame as the front-end released it.
struct FrontEndSample {
  int index = 0;                          ///< Push number (TrackedFrame::index).
  Vec3 correction_rad = Vec3::Zero();     ///< Axis-angle of R_virtual_real.
  Mat3 R_virtual_real = Mat3::Identity();
  Mat3 R_cur_prev = Mat3::Identity();     ///< The real camera's rotation from the previous frame.
  bool rotation_valid = false;            ///< R_cur_prev is measured (StabilizerDiagnostics).
  double cutoff_hz = 0.0;                 ///< The flapping / motor-vibration split used.
  std::optional<double> psnr_raw_db;      ///< Sampled pairs only: previous frame -> this one.
  std::optional<double> psnr_stabilized_db;
};

/// A frame kept raw and as the front-end made it, for the report.
struct FramePair {
  int index = 0;      ///< Push number.
  cv::Mat raw;        ///< The input (grey or BGR).
  cv::Mat front_end;  ///< The stabilized + enhanced image ORB saw.
};

class FrontEndRecorder {
 public:
  struct Options {
    int psnr_every = 5;           ///< One PSNR pair (frames i-1, i) every this many frames.
    double crop_fraction = 0.6;   ///< Central crop for the PSNR (fw_stabilize's default).
    std::vector<int> pair_frames; ///< Push numbers of the frames kept for FramePairs.
  };
  /// `undistort_before`: the front-end outputs an undistorted virtual camera
  /// (the stabilizer is on), so the "before" frames are undistorted too.
  FrontEndRecorder(const CameraModel& camera, bool undistort_before, const Options& options);

  /// The input frame `index` (push number), before it is pushed.
  void OnInput(int index, const cv::Mat& image);
  /// A frame leaving the front-end (System's preprocessed-frame observer).
  void OnPreprocessed(const PreprocessedFrame& frame);

  const std::vector<FrontEndSample>& Samples() const { return samples_; }
  const Options& GetOptions() const { return options_; }
  /// The kept frames whose both halves arrived, in push order.
  std::vector<FramePair> Pairs() const;

 private:
  /// A grey central crop of `image`, undistorted first if asked.
  cv::Mat PsnrCrop(const cv::Mat& image, bool undistort) const;
  bool Kept(int index) const;

  const Options options_;
  const bool undistort_before_;
  cv::Mat undistort_x_, undistort_y_;  ///< Identity-rotation maps into the virtual camera.
  cv::Mat raw_previous_;               ///< Crop of input raw_previous_index_.
  int raw_previous_index_ = -2;
  cv::Mat stabilized_previous_;
  int stabilized_previous_index_ = -2;
  std::vector<std::pair<int, double>> raw_psnr_;  ///< (index, dB) until the frame leaves the front-end.
  std::vector<FrontEndSample> samples_;
  std::vector<FramePair> pairs_;
};

/// Inter-frame PSNR of two same-size grey crops, dB (capped at 100 for identical frames).
double InterFramePsnrDb(const cv::Mat& previous, const cv::Mat& current);

}  // namespace fwslam
