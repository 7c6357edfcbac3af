#pragma once
// What the SLAM threads may ask of local mapping, as narrow interfaces, so
// that no thread holds another's class: Tracking hands keyframes to a
// KeyFrameMapper, LoopClosing pauses a MapperControl during a correction, and
// LocalMapping hands every processed keyframe on through a KeyFrameSink
// (System connects it to LoopClosing's queue). LocalMapping implements both
// interfaces.

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "fwslam/map/key_frame.h"
#include "fwslam/map/map.h"

namespace fwslam {

/// A keyframe on its way through the mapping threads, with the map it belongs to.
struct MappedKeyFrame {
  std::shared_ptr<Map> map;
  std::shared_ptr<KeyFrame> keyframe;
};

/// Where LocalMapping sends each keyframe it has processed (LoopClosing's
/// InsertKeyFrame: its queue, or a synchronous step in deterministic mode).
using KeyFrameSink = std::function<void(MappedKeyFrame)>;

/// Keeps the mapper paused while it lives (move-only): holds the mapper's
/// pause mutex and clears its paused flag when released.
class PauseGuard {
 public:
  PauseGuard() = default;
  PauseGuard(std::unique_lock<std::mutex> lock, std::atomic<bool>* paused)
      : lock_(std::move(lock)), paused_(paused) {}
  PauseGuard(PauseGuard&& other) noexcept : lock_(std::move(other.lock_)), paused_(other.paused_) {
    other.paused_ = nullptr;
  }
  PauseGuard& operator=(PauseGuard&& other) noexcept {
    Release();
    lock_ = std::move(other.lock_);
    paused_ = other.paused_;
    other.paused_ = nullptr;
    return *this;
  }
  PauseGuard(const PauseGuard&) = delete;
  PauseGuard& operator=(const PauseGuard&) = delete;
  ~PauseGuard() { Release(); }
  /// True while it keeps the mapper paused.
  bool Active() const { return lock_.owns_lock(); }

 private:
  void Release() {
    if (paused_) paused_->store(false);
    paused_ = nullptr;
    if (lock_.owns_lock()) lock_.unlock();
  }
  std::unique_lock<std::mutex> lock_;
  std::atomic<bool>* paused_ = nullptr;
};

/// Tracking's view of local mapping: hand over keyframes, and the state the
/// keyframe policy depends on. Thread-safe.
class KeyFrameMapper {
 public:
  virtual ~KeyFrameMapper() = default;
  /// Queues the keyframe (threaded) or maps it before returning (deterministic).
  virtual void InsertKeyFrame(MappedKeyFrame keyframe) = 0;
  /// No keyframe queued or in processing.
  virtual bool IsIdle() const = 0;
  /// A loop correction holds the mapper: no keyframe should be made now.
  virtual bool IsPaused() const = 0;
  /// Asks a running local BA to stop early (a keyframe is waiting).
  virtual void InterruptBA() = 0;
};

/// LoopClosing's view of local mapping: pause it for a correction and see
/// the keyframes it has not started. Thread-safe.
class MapperControl {
 public:
  virtual ~MapperControl() = default;
  /// Stops a running local BA, blocks until the keyframe in processing is
  /// done and keeps the mapper from starting another while the guard lives.
  virtual PauseGuard Pause() = 0;
  /// Keyframes inserted but not yet started.
  virtual std::vector<MappedKeyFrame> PendingKeyFrames() const = 0;
};

}  // namespace fwslam
