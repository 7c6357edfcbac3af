#pragma once
// LoopClosing (ORB-SLAM3's third thread), monocular: for each keyframe that
// LocalMapping hands over
//  1. detection (loop_closing.cc): place candidates from the KeyFrameDatabase
//     (not covisible with the keyframe, scoring at least as well as its
//     weakest covisible), each with the number of consecutive earlier
//     keyframes that found its covisibility group;
//  2. verification (loop_verification.cc): the keyframe's keypoints matched
//     by BoW to the loop side's points, a PnP pose, guided matching, then a
//     RANSAC Sim(3) of the points both maps have and its Ceres refinement;
//     the loop must move the keyframe by no more than drift can explain
//     (max_drift_ratio) and be confirmed consistent_keyframes - 1 times, by
//     earlier keyframes or by the keyframe's covisibles seeing it too;
//  3. correction (loop_correction.cc), with LocalMapping paused: the
//     keyframe's covisible neighbourhood and its points are moved by the
//     Sim(3) (keyframes Tracking made that the mapper has not started move
//     with them), the loop side's points fused into them, the connections
//     refreshed and a loop edge added; the essential graph (spanning tree,
//     strong covisibility, loop edges) is optimized over Sim(3) poses with
//     the loop keyframe fixed, every point follows its reference keyframe,
//     and the map's BigChangeCount() tells Tracking its last pose is stale.
// Threaded: an object owning its std::thread consuming a BlockingQueue.
// Deterministic: InsertKeyFrame runs ProcessOne in the caller's thread.
// Everything below except the statistics is touched only by that one thread.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "fwslam/core/blocking_queue.h"
#include "fwslam/core/timer.h"
#include "fwslam/geometry/sim3.h"
#include "fwslam/map/key_frame.h"
#include "fwslam/map/map.h"
#include "fwslam/matching/orb_matcher.h"
#include "fwslam/place_recognition/key_frame_database.h"
#include "fwslam/slam/mapper_interfaces.h"
#include "fwslam/slam/slam_options.h"

namespace fwslam {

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
  /// during a correction; it must outlive this.
  LoopClosing(const LoopClosingOptions& options, const ORBmatcherOptions& matcher, bool threaded,
              std::shared_ptr<KeyFrameDatabase> database = nullptr, MapperControl* mapper = nullptr);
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

 private:
  struct Group {
    std::unordered_set<KeyFrameId> members;
    int consistency = 0;  ///< Consecutive keyframes that found it again after the first.
  };
  /// A place candidate and the consecutive earlier keyframes that found its group.
  struct Candidate {
    std::shared_ptr<KeyFrame> keyframe;
    int consistency = 0;
  };
  struct Verified {
    std::shared_ptr<KeyFrame> loop;
    Sim3 S_c_w;  ///< The current keyframe in the loop side's world.
    /// Per keypoint of the current keyframe: the loop-side point matched (or null).
    std::vector<std::shared_ptr<MapPoint>> matches;
    std::vector<std::shared_ptr<MapPoint>> loop_points;  ///< The loop side's neighbourhood points.
    double scale = 1.0;
    int num_matches = 0;
  };

  void Run();
  /// Step 1: the place candidates, most consistent first.
  std::vector<Candidate> DetectLoop(const Map& map, const std::shared_ptr<KeyFrame>& keyframe);
  /// Step 2 on one candidate (loop_verification.cc): the geometry.
  bool Verify(const std::shared_ptr<KeyFrame>& keyframe, const std::shared_ptr<KeyFrame>& candidate,
              Verified* out);
  /// Whether the correction's jump of the keyframe's camera centre fits the
  /// drift the path since the loop keyframe can have (max_drift_ratio).
  bool IsPlausibleDrift(const Map& map, const KeyFrame& keyframe, const Verified& loop) const;
  /// Covisibles of `keyframe` that see the loop side where the Sim(3) puts it.
  int CountCovisibleSupport(const KeyFrame& keyframe, const Verified& loop) const;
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

  std::vector<Group> groups_;          ///< Consistency groups of the previous keyframe.
  MapId groups_map_;                   ///< The map groups_ belong to.
  int keyframes_since_loop_ = 0;

  mutable std::mutex stats_mutex_;
  StageStatistics stats_;             ///< Guarded by stats_mutex_.
  StageStatistics correction_stats_;  ///< Guarded by stats_mutex_.
  std::vector<LoopRecord> loops_;     ///< Guarded by stats_mutex_.

  BlockingQueue<MappedKeyFrame> queue_;
  std::atomic<size_t> processed_{0};
  std::thread thread_;  ///< Joined by Shutdown().
};

}  // namespace fwslam
