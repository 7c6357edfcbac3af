#pragma once
// FrontEnd: everything a camera image goes through before Tracking sees it,
// owned by System: the preprocessing chain (stabilizer -> enhancer -> colour
// balance, PreprocessingStage) and ORB extraction on the stabilized
// virtual-camera image within its valid mask. Each stage runs inline or, with
// System.pipelinePreprocessing / System.pipelineExtraction, in a thread of its
// own one frame ahead (fw_preprocess, fw_extract), so Tracking's thread only
// tracks. Both modes give the same frames with the same features.
//
// The stabilizer has a look-ahead, so a frame leaves the front-end a few
// pushes after it went in; Flush() drains the frames still inside. One caller
// thread uses a FrontEnd.

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/one_ahead_stage.h"
#include "fwslam/features/orb_extractor.h"
#include "fwslam/features/orb_extractor_config.h"
#include "fwslam/map/feature_set.h"
#include "fwslam/preprocess/preprocessing_stage.h"

namespace fwslam {

/// A frame out of the front-end with its ORB features.
struct ExtractedFrame {
  PreprocessedFrame input;
  FrameFeatures features;
  /// Wall time of the front-end push that released it, ms (none: a flush).
  std::optional<double> preprocess_ms;
  double extract_ms = 0.0;  ///< ORB extraction, ms (in its stage's thread when pipelined).
};

class FrontEnd {
 public:
  FrontEnd(const PreprocessorConfig& preprocess, const CameraModel& camera, double fps,
           const ORBextractorConfig& orb, bool pipeline_preprocessing, bool pipeline_extraction);
  FrontEnd(const FrontEnd&) = delete;
  FrontEnd& operator=(const FrontEnd&) = delete;

  /// Pushes one image (grey or BGR) taken at `timestamp` seconds; returns the
  /// frames that left the front-end (at most one), in order.
  std::vector<ExtractedFrame> Push(const cv::Mat& image, double timestamp);
  /// The frames still inside, in order.
  std::vector<ExtractedFrame> Flush();

 private:
  ExtractedFrame Extract(ExtractedFrame frame);
  /// Hands the preprocessed frames to extraction; appends what it released.
  void Extract(std::vector<PreprocessedFrame> ready, std::optional<double> preprocess_ms,
               std::vector<ExtractedFrame>* out);

  const ORBextractorConfig orb_;
  PreprocessingStage preprocessor_;  ///< Its own thread with pipeline_preprocessing.
  ORBextractor extractor_;           ///< Used by extraction_'s function only.
  /// Its own thread with pipeline_extraction. Declared after extractor_,
  /// which its worker uses, so it is joined before that goes.
  OneAheadStage<ExtractedFrame, ExtractedFrame> extraction_;
};

}  // namespace fwslam
