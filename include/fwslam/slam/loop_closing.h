#pragma once
// LoopClosing: the third thread of the ORB-SLAM3 architecture. For now only its
// interface: a bounded queue of keyframes from LocalMapping, a thread that
// drains it, and ProcessOne() (a no-op until the loop-closing issue lands:
// place recognition, Sim(3) estimation, loop fusion and pose-graph optimization).

#include <atomic>
#include <memory>
#include <thread>

#include "fwslam/core/blocking_queue.h"
#include "fwslam/map/key_frame.h"
#include "fwslam/map/map.h"

namespace fwslam {

struct MappedKeyFrame {
  std::shared_ptr<Map> map;  ///< The map the keyframe belongs to.
  std::shared_ptr<KeyFrame> keyframe;
};

class LoopClosing {
 public:
  /// threaded: run a thread draining the queue; otherwise InsertKeyFrame calls
  /// ProcessOne in the caller's thread (deterministic mode).
  LoopClosing(bool threaded, size_t queue_capacity);
  ~LoopClosing();
  LoopClosing(const LoopClosing&) = delete;
  LoopClosing& operator=(const LoopClosing&) = delete;

  void InsertKeyFrame(MappedKeyFrame keyframe);
  /// One step on one keyframe (loop detection goes here).
  void ProcessOne(const MappedKeyFrame& keyframe);
  /// Stops the queue, processes what is queued and joins the thread. Idempotent.
  void Shutdown();
  /// Keyframes processed so far.
  size_t NumProcessed() const { return processed_.load(); }

 private:
  void Run();

  BlockingQueue<MappedKeyFrame> queue_;
  std::atomic<size_t> processed_{0};
  std::thread thread_;  ///< Joined by Shutdown().
};

}  // namespace fwslam
