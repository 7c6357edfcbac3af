#include "stabilizer_residual.h"

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "fwslam/core/error.h"
#include "synthetic_rotation.h"

namespace fwslam {
namespace testing {

StabilizedRun RunStabilizer(const RenderedSequence& seq, const StabilizerConfig& config) {
  StabilizedRun run;
  VideoStabilizer stabilizer(config, *seq.camera, seq.fps);
  for (size_t i = 0; i < seq.image_paths.size(); ++i) {
    const cv::Mat image = cv::imread(seq.image_paths[i], cv::IMREAD_GRAYSCALE);
    if (image.empty()) throw Error(seq.image_paths[i] + ": cannot be read");
    if (auto out = stabilizer.Push(seq.times[i], image)) run.frames.push_back(std::move(*out));
  }
  for (auto& out : stabilizer.Flush()) run.frames.push_back(std::move(out));
  return run;
}

JitterResidual MeasureResidual(const RenderedSequence& seq, const std::vector<StabilizedFrame>& frames,
                               double from_s) {
  double sum_before = 0.0, sum_after = 0.0;
  int count = 0;
  for (const auto& frame : frames) {
    if (frame.timestamp < from_s) continue;
    const Mat3 R_w_smooth = seq.T_w_c_smooth.at(frame.index).linear();
    const Mat3 R_w_real = seq.T_w_c.at(frame.index).linear();
    const Mat3 R_w_virtual = R_w_real * frame.R_virtual_real.transpose();
    sum_before += std::pow(AngleDeg(R_w_smooth, R_w_real), 2);
    sum_after += std::pow(AngleDeg(R_w_smooth, R_w_virtual), 2);
    ++count;
  }
  if (count == 0) throw Error("MeasureResidual: no frames after " + std::to_string(from_s) + " s");
  JitterResidual residual;
  residual.before_deg = std::sqrt(sum_before / count);
  residual.after_deg = std::sqrt(sum_after / count);
  return residual;
}

}  // namespace testing
}  // namespace fwslam
