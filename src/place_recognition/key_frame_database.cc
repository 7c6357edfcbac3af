#include "fwslam/place_recognition/key_frame_database.h"

#include <algorithm>
#include <unordered_set>
#include <utility>

#include "fwslam/core/error.h"

namespace fwslam {

void KeyFrameDatabaseOptions::Check() const {
  if (!(min_common_words_ratio > 0.0 && min_common_words_ratio <= 1.0)) {
    throw Error("KeyFrameDatabaseOptions.min_common_words_ratio: must be in (0, 1], got " +
                std::to_string(min_common_words_ratio));
  }
  if (!(min_group_score_ratio > 0.0 && min_group_score_ratio <= 1.0)) {
    throw Error("KeyFrameDatabaseOptions.min_group_score_ratio: must be in (0, 1], got " +
                std::to_string(min_group_score_ratio));
  }
  if (group_size < 0) {
    throw Error("KeyFrameDatabaseOptions.group_size: must be >= 0, got " + std::to_string(group_size));
  }
}

KeyFrameDatabase::KeyFrameDatabase(std::shared_ptr<const OrbVocabulary> vocabulary,
                                   const KeyFrameDatabaseOptions& options)
    : vocabulary_(std::move(vocabulary)), options_(options) {
  if (!vocabulary_) throw Error("KeyFrameDatabase: null vocabulary");
  options_.Check();
  inverted_file_.resize(vocabulary_->WordCount());
}

std::shared_ptr<const BowFeatures> KeyFrameDatabase::Add(const std::shared_ptr<KeyFrame>& keyframe) {
  if (!keyframe) throw Error("KeyFrameDatabase::Add: null keyframe");
  return Add(keyframe, vocabulary_->Compute(keyframe->Features()));
}

std::shared_ptr<const BowFeatures> KeyFrameDatabase::Add(const std::shared_ptr<KeyFrame>& keyframe,
                                                         BowFeatures bow) {
  if (!keyframe) throw Error("KeyFrameDatabase::Add: null keyframe");
  if (bow.features.feature_count() != 0 && bow.features.feature_count() != keyframe->NumFeatures()) {
    throw Error("KeyFrameDatabase::Add: keyframe " + std::to_string(keyframe->Id().value()) + " has " +
                std::to_string(keyframe->NumFeatures()) + " keypoints but its direct index has " +
                std::to_string(bow.features.feature_count()));
  }
  // inverted_file_'s size is fixed at construction: checking it needs no lock.
  for (const bow::BowEntry& entry : bow.bow) {
    if (entry.word >= vocabulary_->WordCount()) {
      throw Error("KeyFrameDatabase::Add: word " + std::to_string(entry.word) + " outside the vocabulary's " +
                  std::to_string(vocabulary_->WordCount()) + " words");
    }
  }
  auto stored = std::make_shared<const BowFeatures>(std::move(bow));
  const KeyFrameId id = keyframe->Id();
  std::lock_guard<std::mutex> lock(mutex_);
  EraseLocked(id);
  for (const bow::BowEntry& entry : stored->bow) inverted_file_[entry.word].push_back(id);
  entries_[id] = Entry{keyframe, stored};
  return stored;
}

void KeyFrameDatabase::Erase(KeyFrameId id) {
  std::lock_guard<std::mutex> lock(mutex_);
  EraseLocked(id);
}

void KeyFrameDatabase::EraseLocked(KeyFrameId id) {
  const auto it = entries_.find(id);
  if (it == entries_.end()) return;
  for (const bow::BowEntry& entry : it->second.bow->bow) {
    std::vector<KeyFrameId>& list = inverted_file_[entry.word];
    list.erase(std::remove(list.begin(), list.end(), id), list.end());
  }
  entries_.erase(it);
}

void KeyFrameDatabase::Clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::vector<KeyFrameId>& list : inverted_file_) list.clear();
  entries_.clear();
}

size_t KeyFrameDatabase::Size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

bool KeyFrameDatabase::Contains(KeyFrameId id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.count(id) != 0;
}

std::shared_ptr<const BowFeatures> KeyFrameDatabase::GetBow(KeyFrameId id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = entries_.find(id);
  return it == entries_.end() ? nullptr : it->second.bow;
}

std::shared_ptr<const BowFeatures> KeyFrameDatabase::GetOrComputeBow(const KeyFrame& keyframe) const {
  std::shared_ptr<const BowFeatures> stored = GetBow(keyframe.Id());
  if (stored) return stored;
  return std::make_shared<const BowFeatures>(vocabulary_->Compute(keyframe.Features()));
}

std::vector<KeyFrameDatabase::Scored> KeyFrameDatabase::ScoreSharingKeyFrames(
    const bow::BowVector& query, const std::vector<KeyFrameId>& excluded, double min_score) const {
  const std::unordered_set<KeyFrameId> skip(excluded.begin(), excluded.end());
  std::vector<std::pair<Entry, double>> survivors;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::unordered_map<KeyFrameId, int> shared_words;
    for (const bow::BowEntry& entry : query) {
      if (entry.word >= inverted_file_.size()) continue;
      for (const KeyFrameId id : inverted_file_[entry.word]) {
        if (skip.count(id) == 0) ++shared_words[id];
      }
    }
    int max_shared = 0;
    for (const auto& [id, count] : shared_words) max_shared = std::max(max_shared, count);
    const double min_shared = options_.min_common_words_ratio * max_shared;
    for (const auto& [id, count] : shared_words) {
      if (count < min_shared) continue;
      const Entry& entry = entries_.at(id);
      const double score = bow::Score(query, entry.bow->bow);
      if (score >= min_score) survivors.emplace_back(entry, score);
    }
  }
  std::vector<Scored> scored;
  scored.reserve(survivors.size());
  for (const auto& [entry, score] : survivors) {
    std::shared_ptr<KeyFrame> keyframe = entry.keyframe.lock();
    if (keyframe && !keyframe->IsBad()) scored.push_back({std::move(keyframe), score});
  }
  // Deterministic order whatever the hash map did.
  std::sort(scored.begin(), scored.end(),
            [](const Scored& a, const Scored& b) { return a.keyframe->Id() < b.keyframe->Id(); });
  return scored;
}

std::vector<PlaceCandidate> KeyFrameDatabase::GroupAndSelect(const std::vector<Scored>& scored) const {
  std::unordered_map<KeyFrameId, size_t> index_of;
  for (size_t i = 0; i < scored.size(); ++i) index_of[scored[i].keyframe->Id()] = i;

  std::vector<PlaceCandidate> groups;
  groups.reserve(scored.size());
  double best_group = 0;
  for (const Scored& member : scored) {
    PlaceCandidate group{member.keyframe, member.score, member.score};
    for (const std::shared_ptr<KeyFrame>& covisible :
         member.keyframe->GetBestCovisibles(static_cast<size_t>(options_.group_size))) {
      const auto it = index_of.find(covisible->Id());
      if (it == index_of.end()) continue;  // shares too few words with the query
      const Scored& other = scored[it->second];
      group.group_score += other.score;
      if (other.score > group.score) {
        group.keyframe = other.keyframe;
        group.score = other.score;
      }
    }
    best_group = std::max(best_group, group.group_score);
    groups.push_back(std::move(group));
  }

  const double min_group = options_.min_group_score_ratio * best_group;
  std::stable_sort(groups.begin(), groups.end(), [](const PlaceCandidate& a, const PlaceCandidate& b) {
    return a.group_score > b.group_score;
  });
  std::vector<PlaceCandidate> selected;
  std::unordered_set<KeyFrameId> taken;
  for (PlaceCandidate& group : groups) {
    if (group.group_score < min_group) break;
    // Several groups may elect the same keyframe: keep its best group.
    if (!taken.insert(group.keyframe->Id()).second) continue;
    selected.push_back(std::move(group));
  }
  return selected;
}

std::vector<PlaceCandidate> KeyFrameDatabase::DetectRelocalizationCandidates(const bow::BowVector& query) const {
  return GroupAndSelect(ScoreSharingKeyFrames(query, {}, 0.0));
}

std::vector<PlaceCandidate> KeyFrameDatabase::DetectLoopCandidates(const KeyFrame& keyframe,
                                                                   double min_score) const {
  const std::shared_ptr<const BowFeatures> bow = GetBow(keyframe.Id());
  if (!bow) {
    throw Error("KeyFrameDatabase::DetectLoopCandidates: keyframe " + std::to_string(keyframe.Id().value()) +
                " is not in the database");
  }
  std::vector<KeyFrameId> excluded{keyframe.Id()};
  for (const auto& [id, weight] : keyframe.GetConnectionWeights()) excluded.push_back(id);
  return GroupAndSelect(ScoreSharingKeyFrames(bow->bow, excluded, min_score));
}

std::vector<PlaceCandidate> KeyFrameDatabase::DetectMergeCandidates(const KeyFrame& keyframe, double min_score,
                                                                    const std::vector<KeyFrameId>& own_map) const {
  const std::shared_ptr<const BowFeatures> bow = GetBow(keyframe.Id());
  if (!bow) {
    throw Error("KeyFrameDatabase::DetectMergeCandidates: keyframe " + std::to_string(keyframe.Id().value()) +
                " is not in the database");
  }
  std::vector<KeyFrameId> excluded = own_map;
  excluded.push_back(keyframe.Id());
  return GroupAndSelect(ScoreSharingKeyFrames(bow->bow, excluded, min_score));
}

}  // namespace fwslam
