#pragma once
// What fw_stabilize measures and writes: mean inter-frame PSNR on a common
// central crop before and after stabilization (the paper's Table III metric),
// the flapping frequency over time and per-frame stage times, as JSON.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/timer.h"
#include "fwslam/preprocess/preprocessor.h"

namespace fwslam {

/// Mean PSNR between consecutive frames over a running sum.
class InterFramePsnr {
 public:
  /// crop_fraction of the width and height kept around the centre, so warped
  /// black borders do not count.
  explicit InterFramePsnr(double crop_fraction) : crop_fraction_(crop_fraction) {}
  void Add(const cv::Mat& grey);
  double Mean() const { return count_ > 0 ? sum_ / count_ : 0.0; }
  int Count() const { return count_; }

 private:
  double crop_fraction_;
  cv::Mat previous_;
  double sum_ = 0.0;
  int count_ = 0;
};

struct FrameRecord {
  int index = 0;
  double timestamp = 0.0;
  StabilizerDiagnostics diagnostics;
  StageTimes times;
};

struct StabilizationReport {
  std::string settings_path;
  std::string sequence_path;
  double crop_fraction = 0.6;
  double psnr_before_db = 0.0;
  double psnr_after_db = 0.0;
  std::vector<FrameRecord> frames;
  StageStatistics statistics;

  /// Writes the JSON document; throws Error naming the file if it cannot.
  void WriteJson(const std::string& path) const;
  /// The short before/after table fw_stabilize prints.
  std::string Table() const;
};

}  // namespace fwslam
