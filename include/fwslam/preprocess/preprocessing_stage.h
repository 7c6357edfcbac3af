#pragma once
// The preprocessing chain as the tracking pipeline's first stage, either
// inline (in the caller's thread) or in a thread of its own, one frame ahead:
// while the caller extracts and tracks frame k, the stage's thread already
// stabilizes and enhances frame k+1, so on two or more cores the front-end
// leaves the tracking thread's critical path.
//
// Both modes give the same frames in the same order with the same pixels (the
// chain is a function of the pushed frames only, so a deterministic run stays
// deterministic); the threaded mode releases each frame one Push later. A
// frame the chain does not take throws in its own Push (in both modes); any
// other error the chain throws is rethrown by the call that would have
// returned that frame's output. Push copies the image (the chain keeps frames for the
// stabilizer's look-ahead), so the caller may reuse its buffer, as
// cv::VideoCapture does. One caller thread uses a stage.

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/one_ahead_stage.h"
#include "fwslam/preprocess/frame_buffer_pool.h"
#include "fwslam/preprocess/preprocessor.h"

namespace fwslam {

class PreprocessingStage {
 public:
  PreprocessingStage(const PreprocessorConfig& config, const CameraModel& camera, double fps, bool threaded);
  PreprocessingStage(const PreprocessingStage&) = delete;
  PreprocessingStage& operator=(const PreprocessingStage&) = delete;

  /// Hands a frame (CV_8UC1 or CV_8UC3) to the chain; returns the frame that
  /// left it, if any, and in `push_ms` the wall time the chain spent on the
  /// push that released it (in the threaded mode the previous push, measured
  /// in the stage's thread; 0 when nothing left).
  std::optional<PreprocessedFrame> Push(double timestamp, const cv::Mat& image, double* push_ms);
  /// The frames still inside, in order.
  std::vector<PreprocessedFrame> Flush();

  const PreprocessorConfig& Config() const { return preprocessor_.Config(); }
  bool Threaded() const { return stage_.Threaded(); }

 private:
  struct Job {
    double timestamp = 0.0;
    cv::Mat image;       // The job's own copy of the caller's frame.
    bool flush = false;  // Flush the chain instead of pushing a frame.
  };
  struct Result {
    std::optional<PreprocessedFrame> frame;
    std::vector<PreprocessedFrame> flushed;
    double push_ms = 0.0;
  };
  Result Process(Job job);

  Preprocessor preprocessor_;  ///< Used by stage_'s function only (CheckFrame, Config: read-only).
  int pushed_ = 0;             ///< Frames pushed; caller thread only.
  FrameBufferPool input_copies_;  ///< The jobs' copies of the caller's frames; caller thread only.
  /// Declared after preprocessor_, which its worker uses, so it is joined first.
  OneAheadStage<Job, Result> stage_;
};

}  // namespace fwslam
