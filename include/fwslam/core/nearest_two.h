#pragma once
// The nearest and second-nearest candidate of one query: the bookkeeping of
// every descriptor search that applies a ratio test (the best must be clearly
// closer than the runner-up, or the match is ambiguous). In core/ so that the
// features, matching and place-recognition searches can all share it.

#include <cstddef>
#include <limits>

namespace fwslam {

/// Offer each candidate's distance; keeps the two smallest distances and the
/// index of the smallest. On a tie with the best, the lower index is best and
/// the other becomes the second (so the ratio test sees the tie, and the result
/// does not depend on the order the candidates come in, e.g. from buckets).
struct NearestTwo {
  /// Distance of a place not filled yet.
  static constexpr int kNone = std::numeric_limits<int>::max();

  int best = kNone;       ///< smallest distance offered (kNone: no candidate yet)
  int second = kNone;     ///< second smallest (kNone: fewer than two candidates)
  size_t best_index = 0;  ///< index of the candidate at `best` (valid once HasBest())

  void Offer(int distance, size_t index) {
    if (distance < best || (distance == best && index < best_index)) {
      second = best;
      best = distance;
      best_index = index;
    } else if (distance < second) {
      second = distance;
    }
  }

  bool HasBest() const { return best != kNone; }
  bool HasSecond() const { return second != kNone; }
};

}  // namespace fwslam
