#pragma once
// LoopClosing (ORB-SLAM3's third thread), monocular: for each keyframe that
// LocalMapping hands over
//  1. detection (loop_closing.cc): place candidates from the KeyFrameDatabase
//     (not covisible with the keyframe, scoring at least as well as its
//     weakest covisible), each with the number of consecutive earlier
//     keyframes that found its covisibility group, and the old keyframe
//     nearest to where the map puts the keyframe (the database misses places
//     whose descriptors changed under blur and jitter);
//  2. verification (loop_verification.cc), on neighbourhoods: the keyframe
//     and its best covisibles (the window) matched by BoW to the candidate's
//     and its covisibles' points, a first pose (PnP of the best-matched window
//     keyframe, or the map's own pose searched within the drift), then every
//     window keyframe's guided matching and motion-only BA; the scale from the
//     depths of the points both maps have; the window keyframes verified on
//     their own points must agree where the loop side is. The loop must move
//     the keyframe by no more than drift can explain (max_drift_ratio) and be
//     confirmed consistent_keyframes - 1 times: by agreeing window keyframes,
//     by earlier keyframes that found the candidate's group, or by the next
//     keyframes verifying the pending hypothesis where it predicts them;
//  3. correction (loop_correction.cc), with LocalMapping paused: the
//     keyframe's covisible neighbourhood and its points are moved by the
//     Sim(3) (keyframes Tracking made that the mapper has not started move
//     with them), the loop side's points fused into them, the connections
//     refreshed and a loop edge added; the essential graph (spanning tree,
//     strong covisibility, loop edges) is optimized over Sim(3) poses with
//     the loop keyframe fixed, every point follows its reference keyframe,
//     and the map's BigChangeCount() tells Tracking its last pose is stale.
// Map merging (with an Atlas and MapMerging.enable): before the loop search,
// the same detection and verification look into the Atlas's other maps
// (KeyFrameDatabase::DetectMergeCandidates; consistency groups and hypothesis
// of their own, no drift bound, no nearby keyframe); a confirmed candidate is
// merged (MapMerging, map_merging.h) instead of closing a loop. Both are steps
// of this one thread, so they never run at once on a map.
// Threaded: an object owning its std::thread consuming a BlockingQueue.
// Deterministic: InsertKeyFrame runs ProcessOne in the caller's thread.
// Everything below except the statistics is touched only by that one thread.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "fwslam/core/blocking_queue.h"
#include "fwslam/core/timer.h"
#include "fwslam/geometry/sim3.h"
#include "fwslam/map/atlas.h"
#include "fwslam/map/key_frame.h"
#include "fwslam/map/map.h"
#include "fwslam/matching/orb_matcher.h"
#include "fwslam/place_recognition/key_frame_database.h"
#include "fwslam/slam/map_merging.h"
#include "fwslam/slam/mapper_interfaces.h"
#include "fwslam/slam/slam_options.h"

namespace fwslam {

/// One keyframe of the window verified against a loop candidate (loop_verification.cc).
struct LoopWindowMember {
  std::shared_ptr<KeyFrame> keyframe;
  std::vector<std::shared_ptr<MapPoint>> matches;  ///< Per keypoint, the loop-side point (or null).
  SE3 T_loop = SE3::Identity();                    ///< Its pose in the loop side's world.
  int inliers = 0;                                 ///< Of its motion-only BA; 0: not verified.
};

/// One accepted and corrected loop.
struct LoopRecord {
  KeyFrameId current;     ///< The keyframe that closed the loop.
  KeyFrameId loop;        ///< The old keyframe it re-observed.
  double scale = 1.0;     ///< Scale of the loop's Sim(3) (drift of the current side).
  int matches = 0;        ///< Keypoints of `current` matched to loop-side points.
  double correction_ms = 0.0;  ///< Correction incl. pose graph (and global BA), ms.
};

class LoopClosing {
 public:
  /// threaded: run a thread draining the queue (options.queue_capacity);
  /// otherwise InsertKeyFrame calls ProcessOne in the caller's thread
  /// (deterministic mode). Without a database (no vocabulary) or with
  /// options.enable off it only counts. Its only RANSAC (cv::solvePnPRansac)
  /// is deterministic. `mapper` (null: none, e.g. in unit tests) is paused
  /// during a correction; it must outlive this. With an `atlas` (and
  /// merging.enable) the active map is merged into another map it meets.
  LoopClosing(const LoopClosingOptions& options, const ORBmatcherOptions& matcher, bool threaded,
              std::shared_ptr<KeyFrameDatabase> database = nullptr, MapperControl* mapper = nullptr,
              std::shared_ptr<Atlas> atlas = nullptr, const MapMergingOptions& merging = {});
  ~LoopClosing();
  LoopClosing(const LoopClosing&) = delete;
  LoopClosing& operator=(const LoopClosing&) = delete;

  void InsertKeyFrame(MappedKeyFrame keyframe);
  /// Detection, verification and correction on one keyframe.
  void ProcessOne(const MappedKeyFrame& keyframe);
  /// Stops the queue, processes what is queued and joins the thread. Idempotent.
  void Shutdown();
  /// Keyframes processed so far.
  size_t NumProcessed() const { return processed_.load(); }

  /// Every keyframe's stage times (detect, verify, correct, total), ms.
  StageStatistics Statistics() const;
  /// Per correction (fuse, pose_graph, global_ba, total), ms.
  StageStatistics CorrectionStatistics() const;
  std::vector<LoopRecord> Loops() const;
  /// Per merge (move, fuse, weld_ba, pose_graph, global_ba, total), ms.
  StageStatistics MergeStatistics() const;
  std::vector<MergeRecord> Merges() const;

 private:
  struct Group {
    std::unordered_set<KeyFrameId> members;
    int consistency = 0;  ///< Consecutive keyframes that found it again after the first.
  };
  /// A place candidate and the consecutive earlier keyframes that found its group.
  struct Candidate {
    std::shared_ptr<KeyFrame> keyframe;
    int consistency = 0;
    bool nearby = false;  ///< Proposed by the map's own poses, not by the database.
  };
  struct Verified {
    std::shared_ptr<KeyFrame> loop;
    Sim3 S_c_w;  ///< The current keyframe in the loop side's world.
    /// Per keypoint of the current keyframe: the loop-side point matched (or null).
    std::vector<std::shared_ptr<MapPoint>> matches;
    std::vector<std::shared_ptr<MapPoint>> loop_points;  ///< The loop side's neighbourhood points.
    double scale = 1.0;
    int num_matches = 0;  ///< Inliers of the anchor (the most-verified window keyframe) and of those agreeing.
    int agreeing = 0;     ///< Other window keyframes verified where the anchor puts them.
    /// Fit for a correction: the scale is known and the matches are enough.
    /// False: the place is seen (a strong anchor, no window keyframe placed
    /// elsewhere) but the scale pairs or the total are short (the first
    /// keyframe back over a place has few points of its own there): one
    /// confirmation of a hypothesis, scale 1 until a complete verification.
    bool complete = true;
    /// This window's scale pairs (loop_verification.cc, LoopScale): a
    /// hypothesis pools them over its sightings.
    std::vector<double> scale_ratios;
  };
  /// A loop verified by a keyframe but not yet confirmed often enough: the
  /// next keyframes check it where it predicts them, without the database.
  struct Hypothesis {
    std::shared_ptr<KeyFrame> loop;
    Sim3 S_loop_current;  ///< The current map's world into the loop side's (x_loop = S x_current).
    int confirmations = 0;
    int failures = 0;     ///< Consecutive keyframes that did not verify it.
    std::vector<double> scale_ratios;  ///< The scale pairs of its sightings so far.
  };
  /// The state of one search: loops look into the keyframe's own map,
  /// merges into the Atlas's other maps.
  struct PlaceSearch {
    explicit PlaceSearch(bool merges = false) : across_maps(merges) {}
    bool across_maps;
    std::vector<Group> groups;              ///< Consistency groups of the previous keyframe.
    std::optional<Hypothesis> hypothesis;   ///< Verified but not yet confirmed, in `map`.
    MapId map;                              ///< The map the groups and the hypothesis belong to.
  };

  void Run();
  /// The old keyframe nearest to where the map puts `keyframe` (same map: off
  /// by the drift alone), looking the same way; null if none is near enough.
  std::shared_ptr<KeyFrame> NearbyKeyFrame(const Map& map, const KeyFrame& keyframe,
                                           const std::unordered_set<KeyFrameId>& near) const;
  /// Step 1: the place candidates of `search`, most consistent first.
  std::vector<Candidate> DetectPlaces(const Map& map, const std::shared_ptr<KeyFrame>& keyframe,
                                      PlaceSearch& search);
  /// Step 2 over the candidates (the pending hypothesis first): true, with
  /// `out`, when one is verified and confirmed often enough.
  bool VerifyCandidates(const Map& map, const std::shared_ptr<KeyFrame>& keyframe,
                        const std::vector<Candidate>& candidates, PlaceSearch& search, Verified* out);
  /// Step 2 on one candidate (loop_verification.cc): the geometry of the
  /// keyframe's window against the candidate's neighbourhood; `predicted`:
  /// the keyframe's pose in the loop side's world a hypothesis predicts.
  /// `earlier_scale_ratios`: the hypothesis' scale pairs, pooled with the window's.
  bool Verify(const Map& map, const std::shared_ptr<KeyFrame>& keyframe, const std::shared_ptr<KeyFrame>& candidate,
              const std::optional<SE3>& predicted, const std::vector<double>& earlier_scale_ratios, Verified* out);
  /// The anchor, the scale and the neighbourhood's consistency of a refined window.
  bool AcceptWindow(const std::shared_ptr<KeyFrame>& keyframe, const std::shared_ptr<KeyFrame>& candidate,
                    std::vector<LoopWindowMember>& members, const std::vector<std::shared_ptr<MapPoint>>& loop_points,
                    const std::vector<double>& earlier_scale_ratios, Verified* out) const;
  /// Whether the correction's jump of the keyframe's camera centre fits the
  /// drift the path since the loop keyframe can have (max_drift_ratio).
  bool IsPlausibleDrift(const Map& map, const KeyFrame& keyframe, const Verified& loop) const;
  /// Length of the path of the map's keyframes from `loop` to `keyframe`, map units.
  static double PathSinceLoop(const Map& map, const KeyFrame& keyframe, const KeyFrame& loop);
  /// Whether the search's pending hypothesis is confirmed by `keyframe`.
  bool ConfirmHypothesis(const Map& map, const std::shared_ptr<KeyFrame>& keyframe, PlaceSearch& search,
                         Verified* out);
  /// Whether `map` is the active map and another map of the Atlas has keyframes to merge with.
  bool OtherMapsToMerge(const std::shared_ptr<Map>& map) const;
  /// The merge of `map` at a verified match (map_merging.h); false if it went stale.
  bool MergeMaps(const std::shared_ptr<Map>& map, const std::shared_ptr<KeyFrame>& keyframe, const Verified& match);
  /// Step 3 (loop_correction.cc); returns the times of its stages.
  StageTimes CorrectLoop(Map& map, const std::shared_ptr<KeyFrame>& keyframe, const Verified& loop);
  /// Optional step 4 (loop_correction.cc): a full BA of the corrected map
  /// while mapping goes on, then, with mapping paused, the keyframes and
  /// points made meanwhile follow their anchors. Returns its time, ms.
  double GlobalBundleAdjustment(Map& map);

  const LoopClosingOptions options_;
  const std::shared_ptr<KeyFrameDatabase> database_;  ///< Thread-safe on its own (its mutex_).
  ORBmatcher matcher_;
  MapperControl* const mapper_;  ///< Not owned; null without a mapper.

  const std::shared_ptr<Atlas> atlas_;   ///< Null: no merging. Thread-safe on its own (its atlas_mutex_).
  std::optional<MapMerging> merging_;   ///< With an Atlas and merging.enable.
  PlaceSearch loop_search_;
  PlaceSearch merge_search_{true};
  int keyframes_since_loop_ = 0;

  mutable std::mutex stats_mutex_;
  StageStatistics stats_;             ///< Guarded by stats_mutex_.
  StageStatistics correction_stats_;  ///< Guarded by stats_mutex_.
  std::vector<LoopRecord> loops_;     ///< Guarded by stats_mutex_.
  StageStatistics merge_stats_;       ///< Guarded by stats_mutex_.
  std::vector<MergeRecord> merges_;   ///< Guarded by stats_mutex_.

  BlockingQueue<MappedKeyFrame> queue_;
  std::atomic<size_t> processed_{0};
  std::thread thread_;  ///< Joined by Shutdown().
};

}  // namespace fwslam
