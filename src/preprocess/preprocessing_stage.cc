#include "fwslam/preprocess/preprocessing_stage.h"

#include <algorithm>

#include "fwslam/core/timer.h"

namespace fwslam {

PreprocessingStage::PreprocessingStage(const PreprocessorConfig& config, const CameraModel& camera, double fps,
                                       bool threaded)
    : preprocessor_(config, camera, fps),
      // Frames in the chain's look-ahead, plus those queued, in work and on their way out.
      input_copies_(static_cast<size_t>(std::max(0, config.stabilizer.lookahead_frames)) + 6),
      stage_([this](Job job) { return Process(std::move(job)); }, threaded, "fw_preprocess") {}

PreprocessingStage::Result PreprocessingStage::Process(Job job) {
  Result result;
  Timer timer;
  if (job.flush) {
    result.flushed = preprocessor_.Flush();
  } else {
    result.frame = preprocessor_.Push(job.timestamp, job.image);
    result.push_ms = result.frame ? timer.ElapsedMs() : 0.0;
  }
  return result;
}

std::optional<PreprocessedFrame> PreprocessingStage::Push(double timestamp, const cv::Mat& image, double* push_ms) {
  // Checked here, so a bad frame throws in this call in both modes.
  preprocessor_.CheckFrame(pushed_, image);
  ++pushed_;  // A rejected frame takes no index, as in the chain.
  // A copy: the chain keeps frames for its look-ahead (measured faster than
  // converting a colour frame to grey here, at 1080p: 12.7 vs 23.6 ms).
  std::optional<Result> result = stage_.Push(Job{timestamp, input_copies_.Copy(image), false});
  if (push_ms) *push_ms = result ? result->push_ms : 0.0;
  if (!result) return std::nullopt;
  return std::move(result->frame);
}

std::vector<PreprocessedFrame> PreprocessingStage::Flush() {
  // Inline the flush job's result comes back from its push; threaded the push
  // returns the last frame's and Flush the flush job's.
  std::vector<Result> results;
  if (std::optional<Result> result = stage_.Push(Job{0.0, cv::Mat(), true})) results.push_back(std::move(*result));
  if (std::optional<Result> result = stage_.Flush()) results.push_back(std::move(*result));
  std::vector<PreprocessedFrame> out;
  for (Result& result : results) {
    if (result.frame) out.push_back(std::move(*result.frame));
    for (PreprocessedFrame& frame : result.flushed) out.push_back(std::move(frame));
  }
  return out;
}

}  // namespace fwslam
