#include "fwslam/preprocess/preprocessing_stage.h"

#include "fwslam/core/error.h"
#include "fwslam/core/thread_name.h"
#include "fwslam/core/timer.h"

namespace fwslam {

PreprocessingStage::PreprocessingStage(const PreprocessorConfig& config, const CameraModel& camera, double fps,
                                       bool threaded)
    : preprocessor_(config, camera, fps), threaded_(threaded) {
  if (threaded_) {
    worker_ = std::thread([this] {
      NameCurrentThread("fw_preprocess");
      Work();
    });
  }
}

PreprocessingStage::~PreprocessingStage() {
  if (!threaded_) return;
  jobs_.Stop();
  results_.Stop();
  worker_.join();
}

PreprocessingStage::Result PreprocessingStage::Process(Job job) {
  Result result;
  try {
    Timer timer;
    if (job.flush) {
      result.flushed = preprocessor_.Flush();
    } else {
      result.frame = preprocessor_.Push(job.timestamp, job.image);
      result.push_ms = result.frame ? timer.ElapsedMs() : 0.0;
    }
  } catch (...) {
    result.error = std::current_exception();
  }
  return result;
}

PreprocessingStage::Result PreprocessingStage::Rethrown(Result result) {
  if (result.error) std::rethrow_exception(result.error);
  return result;
}

PreprocessingStage::Result PreprocessingStage::TakeResult() {
  std::optional<Result> result = results_.Pop();
  if (!result) throw Error("PreprocessingStage: the stage stopped");
  return Rethrown(std::move(*result));
}

void PreprocessingStage::Work() {
  while (std::optional<Job> job = jobs_.Pop()) {
    if (!results_.Push(Process(std::move(*job)))) return;
  }
}

std::optional<PreprocessedFrame> PreprocessingStage::Push(double timestamp, const cv::Mat& image, double* push_ms) {
  // Checked here, so a bad frame throws in this call in both modes.
  preprocessor_.CheckFrame(pushed_, image);
  ++pushed_;  // A rejected frame takes no index, as in the chain.
  // A copy: the chain keeps frames for its look-ahead (measured faster than
  // converting a colour frame to grey here, at 1080p: 12.7 vs 23.6 ms).
  Job job{timestamp, image.clone(), false};
  Result result;
  if (!threaded_) {
    result = Rethrown(Process(std::move(job)));
  } else {
    // Queue this frame first, then wait for the previous one: the worker
    // starts on this frame while the caller goes on with the previous one.
    const bool had_pending = result_pending_;
    if (!jobs_.Push(std::move(job))) throw Error("PreprocessingStage: pushed after the stage stopped");
    result_pending_ = true;  // This frame's, whether or not the previous one's rethrows.
    if (had_pending) result = TakeResult();
  }
  if (push_ms) *push_ms = result.push_ms;
  return std::move(result.frame);
}

std::vector<PreprocessedFrame> PreprocessingStage::Flush() {
  if (!threaded_) return Rethrown(Process(Job{0.0, cv::Mat(), true})).flushed;
  std::vector<PreprocessedFrame> out;
  if (result_pending_) {
    result_pending_ = false;
    Result last = TakeResult();
    if (last.frame) out.push_back(std::move(*last.frame));
  }
  if (!jobs_.Push(Job{0.0, cv::Mat(), true})) throw Error("PreprocessingStage: flushed after the stage stopped");
  for (PreprocessedFrame& frame : TakeResult().flushed) out.push_back(std::move(frame));
  return out;
}

}  // namespace fwslam
