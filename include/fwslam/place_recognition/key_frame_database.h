#pragma once
// KeyFrameDatabase: inverted file (word -> keyframes containing it) over the
// keyframes' bag-of-words vectors, answering "which keyframes look like this
// image?" for relocalization (Tracking), loop detection and map merging
// (LoopClosing: loops in the keyframe's map, merges with the other maps).
//
// Query (both kinds), after Galvez-Lopez & Tardos 2012 / ORB-SLAM:
//  1. every keyframe sharing a word with the query is counted (shared words);
//  2. keyframes sharing at least min_common_words_ratio x the best count are
//     scored with the BoW L1 score;
//  3. each scored keyframe forms a group with its best covisibles; the group
//     score is the sum of the scores of the group's scored members, and the
//     group is represented by its best-scoring member (covisibility-group
//     scoring: a place seen by several connected keyframes beats one lucky
//     keyframe);
//  4. groups scoring at least min_group_score_ratio x the best group are
//     returned, one keyframe each, by decreasing group score.
//
// The database stores each keyframe's BowFeatures (Frame/KeyFrame carry none)
// and refers to keyframes weakly: it never keeps an erased keyframe alive, and
// bad (erased) keyframes are skipped by queries even before Erase() is called.
//
// Threads: LocalMapping adds, LocalMapping/LoopClosing erase, Tracking and
// LoopClosing query. Everything is guarded by mutex_; queries hold it only while
// reading the inverted file and the stored BoW, then release it before reading
// covisibility (KeyFrame locks), so no KeyFrame lock is ever taken under mutex_.

#include <cstddef>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "bow/bow_vector.h"
#include "fwslam/map/ids.h"
#include "fwslam/map/key_frame.h"
#include "fwslam/place_recognition/orb_vocabulary.h"

namespace fwslam {

struct KeyFrameDatabaseOptions {
  /// Step 2: keep keyframes sharing at least this fraction (0..1] of the
  /// largest shared-word count (ORB-SLAM: 0.8).
  double min_common_words_ratio = 0.8;
  /// Step 4: keep groups scoring at least this fraction (0..1] of the best
  /// group (ORB-SLAM: 0.75).
  double min_group_score_ratio = 0.75;
  /// Step 3: covisibles (by decreasing weight) that join a candidate's group.
  int group_size = 10;

  /// Throws Error naming the first out-of-range option.
  void Check() const;
};

/// One place hypothesis: the best keyframe of a group and the scores.
struct PlaceCandidate {
  std::shared_ptr<KeyFrame> keyframe;
  double score = 0;        ///< BoW score of `keyframe` against the query, [0, 1].
  double group_score = 0;  ///< Sum over the group's scored members.
};

class KeyFrameDatabase {
 public:
  explicit KeyFrameDatabase(std::shared_ptr<const OrbVocabulary> vocabulary,
                            const KeyFrameDatabaseOptions& options = {});
  KeyFrameDatabase(const KeyFrameDatabase&) = delete;
  KeyFrameDatabase& operator=(const KeyFrameDatabase&) = delete;

  const OrbVocabulary& Vocabulary() const { return *vocabulary_; }
  const KeyFrameDatabaseOptions& Options() const { return options_; }

  /// Computes the keyframe's BoW with the vocabulary, stores and indexes it;
  /// returns the stored BoW. Re-adding a keyframe replaces its entry.
  std::shared_ptr<const BowFeatures> Add(const std::shared_ptr<KeyFrame>& keyframe);
  /// Same with a BoW computed by the caller (e.g. the Frame's, reused when the
  /// frame becomes a keyframe).
  std::shared_ptr<const BowFeatures> Add(const std::shared_ptr<KeyFrame>& keyframe, BowFeatures bow);
  /// Removes the keyframe from the inverted file; no-op for an unknown id.
  void Erase(KeyFrameId id);
  void Clear();

  size_t Size() const;
  bool Contains(KeyFrameId id) const;
  /// The stored BoW of a keyframe (needed by SearchByBoW); null if not added.
  std::shared_ptr<const BowFeatures> GetBow(KeyFrameId id) const;
  /// The stored BoW, or one computed now (not stored) for a keyframe not added
  /// yet, e.g. Tracking's newest keyframe still queued for LocalMapping.
  std::shared_ptr<const BowFeatures> GetOrComputeBow(const KeyFrame& keyframe) const;

  /// Relocalization: keyframes that look like a frame with BoW `query`, best
  /// group first. Empty when no keyframe shares a word.
  std::vector<PlaceCandidate> DetectRelocalizationCandidates(const bow::BowVector& query) const;

  /// Loop detection for `keyframe` (its stored BoW; throws Error if it was not
  /// added): as above, ignoring the keyframe itself and every keyframe connected
  /// to it in the covisibility graph, and only keyframes scoring >= min_score
  /// (LoopClosing passes the lowest score of the keyframe's covisibles).
  std::vector<PlaceCandidate> DetectLoopCandidates(const KeyFrame& keyframe, double min_score) const;

  /// Map merging for `keyframe`: as DetectLoopCandidates, among the keyframes
  /// of the other maps only (`own_map`: every keyframe of the keyframe's map,
  /// left out like its covisibles), so the shared-word and group thresholds
  /// are relative to the best place of the other maps, not to the recent past.
  std::vector<PlaceCandidate> DetectMergeCandidates(const KeyFrame& keyframe, double min_score,
                                                    const std::vector<KeyFrameId>& own_map) const;

 private:
  struct Entry {
    std::weak_ptr<KeyFrame> keyframe;
    std::shared_ptr<const BowFeatures> bow;
  };
  struct Scored {
    std::shared_ptr<KeyFrame> keyframe;
    double score = 0;
  };

  /// Steps 1-2 under mutex_: keyframes not in `excluded` sharing enough words,
  /// with their score, if >= min_score. Alive, not bad.
  std::vector<Scored> ScoreSharingKeyFrames(const bow::BowVector& query,
                                            const std::vector<KeyFrameId>& excluded, double min_score) const;
  /// Steps 3-4 (no lock of ours held).
  std::vector<PlaceCandidate> GroupAndSelect(const std::vector<Scored>& scored) const;
  /// Requires mutex_ held.
  void EraseLocked(KeyFrameId id);

  const std::shared_ptr<const OrbVocabulary> vocabulary_;
  const KeyFrameDatabaseOptions options_;

  mutable std::mutex mutex_;
  /// Per word id: the keyframes whose BoW contains it. Guarded by mutex_.
  std::vector<std::vector<KeyFrameId>> inverted_file_;
  std::unordered_map<KeyFrameId, Entry> entries_;  ///< Guarded by mutex_.
};

}  // namespace fwslam
