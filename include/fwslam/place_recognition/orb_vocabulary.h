#pragma once
// OrbVocabulary: the project's ORB vocabulary (bow::Vocabulary, Thirdparty/bow)
// seen from SLAM: loads the file with fwslam::Error on failure and turns a
// frame's descriptors into its bag-of-words vector plus direct index.
//
// Frame and KeyFrame (module map) hold no BoW, so the BoW of an image is a
// separate value (BowFeatures): Tracking computes it for the current Frame and
// passes it explicitly; the KeyFrameDatabase stores the keyframes' BoW by id.
// The vocabulary is immutable once loaded, so every const call is thread-safe.

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "bow/bow_vector.h"
#include "bow/vocabulary.h"
#include "fwslam/map/feature_set.h"

namespace fwslam {

struct OrbVocabularyOptions {
  /// Depth below the root (1..vocabulary levels) at which the direct index
  /// groups features for BoW matching. 2 on the project's k = 10, L = 5 tree
  /// gives 100 nodes, the granularity of ORB-SLAM3's "4 levels up" on k = 10, L = 6.
  int direct_index_level = 2;

  /// Throws Error naming the first out-of-range option.
  void Check() const;
};

/// The BoW of one image: TF-IDF word histogram (for scoring) and direct index
/// (node at direct_index_level -> keypoint indices, for matching).
struct BowFeatures {
  bow::BowVector bow;
  bow::FeatureVector features;
};

class OrbVocabulary {
 public:
  /// Loads a bow binary vocabulary. Throws Error("<path>: <problem>") for a
  /// missing, truncated or corrupt file, and when direct_index_level exceeds
  /// the file's depth.
  static std::shared_ptr<const OrbVocabulary> Load(const std::string& path,
                                                    const OrbVocabularyOptions& options = {});
  /// Wraps an already built vocabulary (tests train small ones).
  OrbVocabulary(bow::Vocabulary vocabulary, const OrbVocabularyOptions& options = {});

  /// BoW of N x 32 CV_8U descriptors (row i = keypoint i). An empty Mat gives
  /// empty vectors. Throws Error for a wrong type or width.
  BowFeatures Compute(const cv::Mat& descriptors) const;
  BowFeatures Compute(const FeatureSet& features) const { return Compute(features.Descriptors()); }

  size_t WordCount() const { return vocabulary_.word_count(); }
  const OrbVocabularyOptions& Options() const { return options_; }
  const bow::Vocabulary& Vocabulary() const { return vocabulary_; }

 private:
  bow::Vocabulary vocabulary_;
  OrbVocabularyOptions options_;
};

}  // namespace fwslam
