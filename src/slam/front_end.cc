#include "fwslam/slam/front_end.h"

#include "fwslam/core/timer.h"

namespace fwslam {

FrontEnd::FrontEnd(const PreprocessorConfig& preprocess, const CameraModel& camera, double fps,
                   const ORBextractorConfig& orb, bool pipeline_preprocessing, bool pipeline_extraction)
    : orb_(orb),
      preprocessor_(preprocess, camera, fps, pipeline_preprocessing),
      extractor_(orb),
      extraction_([this](ExtractedFrame frame) { return Extract(std::move(frame)); }, pipeline_extraction,
                  "fw_extract") {}

std::vector<ExtractedFrame> FrontEnd::Push(const cv::Mat& image, double timestamp) {
  double preprocess_ms = 0.0;
  std::optional<PreprocessedFrame> ready = preprocessor_.Push(timestamp, image, &preprocess_ms);
  std::vector<PreprocessedFrame> released;
  if (ready) released.push_back(std::move(*ready));
  std::vector<ExtractedFrame> out;
  Extract(std::move(released), preprocess_ms, &out);
  return out;
}

std::vector<ExtractedFrame> FrontEnd::Flush() {
  std::vector<ExtractedFrame> out;
  Extract(preprocessor_.Flush(), std::nullopt, &out);
  if (std::optional<ExtractedFrame> last = extraction_.Flush()) out.push_back(std::move(*last));
  return out;
}

void FrontEnd::Extract(std::vector<PreprocessedFrame> ready, std::optional<double> preprocess_ms,
                       std::vector<ExtractedFrame>* out) {
  for (PreprocessedFrame& frame : ready) {
    ExtractedFrame item;
    item.input = std::move(frame);
    // The push's cost is charged to the frame it released (a flush's to none).
    item.preprocess_ms = preprocess_ms;
    preprocess_ms.reset();
    if (std::optional<ExtractedFrame> extracted = extraction_.Push(std::move(item))) {
      out->push_back(std::move(*extracted));
    }
  }
}

ExtractedFrame FrontEnd::Extract(ExtractedFrame frame) {
  Timer timer;
  extractor_.Extract(frame.input.grey, frame.input.mask, &frame.features.keypoints, &frame.features.descriptors);
  frame.features.pyramid = ScalePyramid::Make(orb_.num_levels, orb_.scale_factor);
  frame.extract_ms = timer.ElapsedMs();
  return frame;
}

}  // namespace fwslam
