#pragma once
// LocalMapping (ORB-SLAM3's second thread): for each new keyframe
//  1. ProcessNewKeyFrame: refresh its points' normals, depth ranges and
//     descriptors, update covisibility and the spanning tree;
//  2. MapPointCulling: erase recent points rarely found or seen by too few;
//  3. CreateNewMapPoints: triangulate unmatched keypoints with the best
//     covisibles under the epipolar constraint, with parallax, cheirality,
//     reprojection and scale-consistency checks;
//  4. SearchInNeighbors: fuse duplicates with first and second neighbours;
//  5. local bundle adjustment (Ceres via the optimization module), aborted
//     when a new keyframe arrives;
//  6. KeyFrameCulling: erase keyframes whose points are mostly (90 %) seen by
//     at least three others at the same or a finer scale.
// Threaded: an object owning its std::thread consuming a BlockingQueue.
// Deterministic: InsertKeyFrame runs ProcessOne in the caller's thread.

#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "fwslam/core/blocking_queue.h"
#include "fwslam/core/timer.h"
#include "fwslam/matching/orb_matcher.h"
#include "fwslam/place_recognition/key_frame_database.h"
#include "fwslam/slam/mapper_interfaces.h"
#include "fwslam/slam/slam_options.h"

namespace fwslam {

class LocalMapping final : public KeyFrameMapper, public MapperControl {
 public:
  /// `next` receives every processed keyframe (System connects it to
  /// LoopClosing); it may be empty. `database` (null without vocabulary) gets
  /// every processed keyframe and loses every culled one.
  LocalMapping(const LocalMappingOptions& options, const ORBmatcherOptions& matcher, bool threaded,
               KeyFrameSink next, std::shared_ptr<KeyFrameDatabase> database = nullptr);
  ~LocalMapping() override;
  LocalMapping(const LocalMapping&) = delete;
  LocalMapping& operator=(const LocalMapping&) = delete;

  /// Queues the keyframe (threaded: also aborts a running local BA) or, in
  /// deterministic mode, processes it before returning.
  void InsertKeyFrame(MappedKeyFrame keyframe) override;
  /// All steps above on one keyframe, in the caller's thread.
  void ProcessOne(const MappedKeyFrame& keyframe);
  /// True when no keyframe is queued or being processed (Tracking's insertion
  /// policy inserts more eagerly then).
  bool IsIdle() const override { return busy_.load() == 0; }
  /// Asks a running local BA to stop early (a new keyframe is coming).
  void InterruptBA() override { abort_ba_.store(true); }
  /// LoopClosing's correction: asks a running local BA to stop, blocks until
  /// the keyframe in processing (if any) is done and keeps the mapper from
  /// starting another while the guard lives. Queued keyframes wait (see
  /// PendingKeyFrames). The hand-off to the sink is outside the paused
  /// section, so the loop thread (or, deterministic, the same thread) can
  /// always take it.
  PauseGuard Pause() override;
  /// True from Pause() until its guard is released: Tracking inserts no
  /// keyframe then (it would be mapped with a pose from before the correction).
  bool IsPaused() const override { return paused_.load(); }
  /// Keyframes inserted but not yet started: while paused, the ones a
  /// correction must carry along with the keyframes it moves.
  std::vector<MappedKeyFrame> PendingKeyFrames() const override;
  /// Stops the queue, processes what is queued, joins the thread. Idempotent.
  void Shutdown();

  /// Per-keyframe stage times (process, cull, triangulate, fuse, local_ba, kf_cull, total), ms.
  StageStatistics Statistics() const;
  size_t NumProcessed() const { return processed_.load(); }

 private:
  struct RecentPoint {
    std::weak_ptr<MapPoint> point;
    size_t created_at = 0;  ///< Value of processed_ when the point was made.
  };

  void Run();
  void ForgetPending(const std::shared_ptr<KeyFrame>& keyframe);
  void ProcessNewKeyFrame(Map& map, const std::shared_ptr<KeyFrame>& keyframe);
  void MapPointCulling(Map& map);
  void CreateNewMapPoints(Map& map, const std::shared_ptr<KeyFrame>& keyframe);
  void SearchInNeighbors(Map& map, const std::shared_ptr<KeyFrame>& keyframe);
  void LocalBundleAdjustment(Map& map, const std::shared_ptr<KeyFrame>& keyframe);
  void KeyFrameCulling(Map& map, const std::shared_ptr<KeyFrame>& keyframe);

  const LocalMappingOptions options_;
  const bool threaded_;
  const KeyFrameSink next_;  ///< Called by the mapping thread only.
  ORBmatcher matcher_;
  const std::shared_ptr<KeyFrameDatabase> database_;  ///< Thread-safe on its own (its mutex_).

  BlockingQueue<MappedKeyFrame> queue_;
  std::atomic<int> busy_{0};  ///< Keyframes queued or in processing.
  std::atomic<bool> abort_ba_{false};
  std::atomic<size_t> processed_{0};
  std::deque<RecentPoint> recent_points_;  ///< Only touched by the mapping thread.
  std::mutex pause_mutex_;  ///< Held by ProcessOne's mapping steps and by a PauseGuard.
  std::atomic<bool> paused_{false};
  mutable std::mutex pending_mutex_;
  std::vector<MappedKeyFrame> pending_;  ///< Guarded by pending_mutex_ (threaded mode only).

  mutable std::mutex stats_mutex_;
  StageStatistics stats_;  ///< Guarded by stats_mutex_.

  std::thread thread_;  ///< Joined by Shutdown().
};

}  // namespace fwslam
