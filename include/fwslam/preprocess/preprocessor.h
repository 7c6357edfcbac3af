#pragma once
// The preprocessing chain that runs before ORB extraction (paper Fig. 2-3):
// VideoStabilizer -> ContrastEnhancer (-> ColorBalance for colour output).
// Each stage can be switched off. Grey output is what ORB sees; a colour
// output is made only when keep_colour is set.
//
// With the stabilizer on, images are undistorted virtual-camera images (the
// real intrinsics, no distortion) and R_virtual_real relates the two cameras
// (see video_stabilizer.h). With it off, images keep the real lens
// (`undistorted` is false) and R_virtual_real is the identity.

#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/timer.h"
#include "fwslam/preprocess/color_balance.h"
#include "fwslam/preprocess/contrast_enhancer.h"
#include "fwslam/preprocess/video_stabilizer.h"

namespace fwslam {

struct PreprocessorConfig {
  bool stabilizer_enable = true;    ///< Stabilizer.enable
  StabilizerConfig stabilizer;      ///< Stabilizer.*
  bool enhancer_enable = true;      ///< Enhancer.enable
  ContrastEnhancerConfig enhancer;  ///< Enhancer.*
  bool color_balance_enable = true; ///< Enhancer.color_balance: CIELAB balance of the colour output.
  ColorBalanceConfig color_balance; ///< Enhancer.color_balance_*
  bool keep_colour = false;         ///< Also produce a colour output (needs colour input).
  void Check() const;
};

struct PreprocessedFrame {
  int index = 0;
  double timestamp = 0.0;
  cv::Mat grey;                     ///< CV_8UC1, what ORB sees.
  cv::Mat stabilized_grey;          ///< CV_8UC1 before enhancement (for stabilization metrics).
  cv::Mat colour;                   ///< CV_8UC3 when keep_colour and the input was colour; else empty.
  cv::Mat mask;                     ///< CV_8U, 255 = valid pixel.
  bool undistorted = false;         ///< True when the stabilizer produced a virtual pinhole image.
  Mat3 R_virtual_real = Mat3::Identity();
  StabilizerDiagnostics diagnostics;///< Zero when the stabilizer is off.
  StageTimes times;                 ///< flow, fit, fft, remap, enhance, colour (ms).
};

class Preprocessor {
 public:
  Preprocessor(const PreprocessorConfig& config, const CameraModel& camera, double fps);

  /// Pushes a frame (CV_8UC1 or CV_8UC3); returns the frame that became ready, if any.
  /// The stabilizer keeps a reference to the frame for its look-ahead: its
  /// pixels must not change until it is output (PreprocessingStage copies).
  std::optional<PreprocessedFrame> Push(double timestamp, const cv::Mat& image);
  /// Throws Error ("Preprocessor: frame <index> ...") unless `image` is a frame
  /// the chain takes: non-empty, the camera's size, CV_8UC1 or CV_8UC3. Reads
  /// only the configuration, so another thread may call it during a Push.
  void CheckFrame(int index, const cv::Mat& image) const;
  /// The frames still held back by the stabilizer's look-ahead.
  std::vector<PreprocessedFrame> Flush();

  const PreprocessorConfig& Config() const { return config_; }

 private:
  PreprocessedFrame Finish(StabilizedFrame frame);

  PreprocessorConfig config_;
  std::unique_ptr<VideoStabilizer> stabilizer_;  ///< Null when disabled.
  ContrastEnhancer enhancer_;
  ColorBalance color_balance_;
  int next_index_ = 0;
  cv::Size size_;
};

}  // namespace fwslam
