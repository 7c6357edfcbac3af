#pragma once
// The current frame's bag-of-words, computed at most once per frame and
// shared by the parts of Tracking that need it (reference-keyframe tracking
// by BoW, relocalization). Tracking thread only.

#include <optional>

#include "fwslam/map/frame.h"
#include "fwslam/place_recognition/orb_vocabulary.h"

namespace fwslam {

class FrameBowCache {
 public:
  /// `vocabulary` must outlive this.
  explicit FrameBowCache(const OrbVocabulary& vocabulary) : vocabulary_(vocabulary) {}

  const BowFeatures& Of(const Frame& frame) {
    if (!bow_ || frame_ != frame.Id()) {
      bow_ = vocabulary_.Compute(frame.Features());
      frame_ = frame.Id();
    }
    return *bow_;
  }

 private:
  const OrbVocabulary& vocabulary_;
  std::optional<BowFeatures> bow_;  ///< Of frame frame_.
  FrameId frame_;
};

}  // namespace fwslam
