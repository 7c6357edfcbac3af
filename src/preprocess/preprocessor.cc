#include "fwslam/preprocess/preprocessor.h"

#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"

namespace fwslam {

void PreprocessorConfig::Check() const {
  stabilizer.Check();
  enhancer.Check();
  color_balance.Check();
}

Preprocessor::Preprocessor(const PreprocessorConfig& config, const CameraModel& camera, double fps)
    : config_(config),
      enhancer_(config.enhancer),
      color_balance_(config.color_balance),
      size_(camera.width, camera.height) {
  config_.Check();
  if (config_.stabilizer_enable) stabilizer_ = std::make_unique<VideoStabilizer>(config_.stabilizer, camera, fps);
}

void Preprocessor::CheckFrame(int index, const cv::Mat& image) const {
  const std::string where = "Preprocessor: frame " + std::to_string(index);
  if (image.empty()) throw Error(where + " is empty");
  if (image.size() != size_)
    throw Error(where + " is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", the camera is " +
                std::to_string(size_.width) + "x" + std::to_string(size_.height));
  if (image.type() != CV_8UC1 && image.type() != CV_8UC3) throw Error(where + " must be 8-bit grey or BGR");
}

std::optional<PreprocessedFrame> Preprocessor::Push(double timestamp, const cv::Mat& image) {
  CheckFrame(next_index_, image);
  const int index = next_index_++;
  if (stabilizer_) {
    // Without a colour output only the grey image is warped: one channel to
    // remap instead of three (the stabilizer measures motion on grey anyway).
    cv::Mat input = image;
    if (!config_.keep_colour && image.type() == CV_8UC3) cv::cvtColor(image, input, cv::COLOR_BGR2GRAY);
    std::optional<StabilizedFrame> frame = stabilizer_->Push(timestamp, input);
    if (!frame) return std::nullopt;
    return Finish(std::move(*frame));
  }
  StabilizedFrame frame;
  frame.index = index;
  frame.timestamp = timestamp;
  frame.image = image;
  frame.mask = cv::Mat(image.size(), CV_8U, cv::Scalar(255));
  return Finish(std::move(frame));
}

std::vector<PreprocessedFrame> Preprocessor::Flush() {
  std::vector<PreprocessedFrame> out;
  if (!stabilizer_) return out;
  for (StabilizedFrame& frame : stabilizer_->Flush()) out.push_back(Finish(std::move(frame)));
  return out;
}

PreprocessedFrame Preprocessor::Finish(StabilizedFrame frame) {
  PreprocessedFrame out;
  out.index = frame.index;
  out.timestamp = frame.timestamp;
  out.mask = frame.mask;
  out.undistorted = stabilizer_ != nullptr;
  out.R_virtual_real = frame.R_virtual_real;
  out.diagnostics = frame.diagnostics;
  out.times = frame.times;
  const bool colour_in = frame.image.channels() == 3;
  Timer timer;
  cv::Mat grey = frame.image;
  if (colour_in) cv::cvtColor(frame.image, grey, cv::COLOR_BGR2GRAY);
  out.stabilized_grey = grey;
  out.grey = config_.enhancer_enable ? enhancer_.EnhanceGrey(grey) : grey;
  out.times.Add("enhance", timer.ElapsedMs());
  timer.Restart();
  if (config_.keep_colour && colour_in) {
    // One CIELAB round trip for both the L enhancement and the a/b balance.
    cv::Mat lab;
    cv::cvtColor(frame.image, lab, cv::COLOR_BGR2Lab);
    if (config_.enhancer_enable) enhancer_.EnhanceLab(&lab);
    if (config_.color_balance_enable) color_balance_.BalanceLab(&lab);
    cv::cvtColor(lab, out.colour, cv::COLOR_Lab2BGR);
  }
  out.times.Add("colour", timer.ElapsedMs());
  return out;
}

}  // namespace fwslam
