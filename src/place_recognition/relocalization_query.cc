#include "fwslam/place_recognition/relocalization_query.h"

#include <utility>

#include "fwslam/core/error.h"

namespace fwslam {

void RelocalizationQueryOptions::Check() const {
  if (min_matches < 0) {
    throw Error("RelocalizationQueryOptions.min_matches: must be >= 0, got " + std::to_string(min_matches));
  }
  matcher.Check();
}

std::vector<RelocalizationCandidate> QueryRelocalization(const KeyFrameDatabase& database, const Frame& frame,
                                                         const BowFeatures& frame_bow,
                                                         const RelocalizationQueryOptions& options) {
  options.Check();
  const BowMatcher matcher(options.matcher);
  std::vector<RelocalizationCandidate> out;
  for (PlaceCandidate& place : database.DetectRelocalizationCandidates(frame_bow.bow)) {
    // Erased between the query and now: its BoW is gone, skip it.
    const std::shared_ptr<const BowFeatures> keyframe_bow = database.GetBow(place.keyframe->Id());
    if (!keyframe_bow) continue;
    std::vector<BowMatch> matches =
        matcher.SearchByBoW(*place.keyframe, keyframe_bow->features, frame, frame_bow.features);
    if (static_cast<int>(matches.size()) < options.min_matches) continue;
    out.push_back({std::move(place), std::move(matches)});
  }
  return out;
}

}  // namespace fwslam
