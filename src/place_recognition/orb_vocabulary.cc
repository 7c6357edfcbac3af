#include "fwslam/place_recognition/orb_vocabulary.h"

#include <utility>

#include "bow/error.h"
#include "bow/opencv.h"
#include "fwslam/core/error.h"

namespace fwslam {

void OrbVocabularyOptions::Check() const {
  if (direct_index_level < 1) {
    throw Error("OrbVocabularyOptions.direct_index_level: must be >= 1, got " +
                std::to_string(direct_index_level));
  }
}

std::shared_ptr<const OrbVocabulary> OrbVocabulary::Load(const std::string& path,
                                                         const OrbVocabularyOptions& options) {
  options.Check();
  bow::Vocabulary vocabulary;
  try {
    vocabulary = bow::Vocabulary::Load(path);
  } catch (const bow::Error& e) {
    // bow's messages already read "<path>: <problem>".
    throw Error(e.what());
  }
  if (options.direct_index_level > vocabulary.levels()) {
    ThrowInputError(path, "direct_index_level " + std::to_string(options.direct_index_level) +
                              " exceeds the vocabulary's " + std::to_string(vocabulary.levels()) + " levels");
  }
  return std::make_shared<const OrbVocabulary>(std::move(vocabulary), options);
}

OrbVocabulary::OrbVocabulary(bow::Vocabulary vocabulary, const OrbVocabularyOptions& options)
    : vocabulary_(std::move(vocabulary)), options_(options) {
  options_.Check();
  if (vocabulary_.empty()) throw Error("OrbVocabulary: empty vocabulary");
  if (options_.direct_index_level > vocabulary_.levels()) {
    throw Error("OrbVocabularyOptions.direct_index_level: " + std::to_string(options_.direct_index_level) +
                " exceeds the vocabulary's " + std::to_string(vocabulary_.levels()) + " levels");
  }
}

BowFeatures OrbVocabulary::Compute(const cv::Mat& descriptors) const {
  BowFeatures out;
  if (descriptors.empty()) return out;
  try {
    // ViewOf needs continuous rows; a ROI of a larger Mat is cloned.
    const cv::Mat continuous = descriptors.isContinuous() ? descriptors : descriptors.clone();
    vocabulary_.Transform(bow::ViewOf(continuous), &out.bow, &out.features, options_.direct_index_level);
  } catch (const bow::Error& e) {
    throw Error(std::string("OrbVocabulary::Compute: ") + e.what());
  }
  return out;
}

}  // namespace fwslam
