#pragma once
// MessageBroadcaster: one producer hands the latest message of each channel
// (the viewer's frame and map streams) to any number of readers (the open
// pages), each reading at its own pace. A reader that is slow gets the
// newest message when it is ready and misses the ones in between; the
// producer never waits for a reader: Publish holds the mutex only to swap a
// pointer, and readers copy the pointer out before writing to their socket.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace fwslam {

class MessageBroadcaster {
 public:
  using Message = std::shared_ptr<const std::string>;

  /// What one reader has seen: the version of each channel it last took.
  struct Cursor {
    std::vector<uint64_t> seen;
  };

  explicit MessageBroadcaster(size_t channels);

  /// Makes `message` the latest of `channel` (0 <= channel < channels) and
  /// wakes the readers. Never blocks on a reader.
  void Publish(size_t channel, std::string message);
  /// Waits up to `timeout` for a message on any channel newer than the
  /// cursor's, returns the latest of each such channel (in channel order) and
  /// advances the cursor. Empty after a timeout or once stopped. A new
  /// Cursor gets the latest message of every channel that has one.
  std::vector<Message> WaitNewer(Cursor& cursor, std::chrono::milliseconds timeout);
  /// Wakes every reader; WaitNewer returns at once from then on.
  void Stop();
  bool Stopped() const;

  /// Readers registered with a Reader, for "is any page open". Lock-free,
  /// so a producer asking never waits for a reader.
  size_t Readers() const { return readers_.load(std::memory_order_relaxed); }
  /// Waits up to `timeout` until no Reader is left (after Stop(), while the
  /// open streams end); returns whether none is.
  bool WaitForNoReaders(std::chrono::milliseconds timeout);

  /// Counts a reader while it lives (a connection's lifetime).
  class Reader {
   public:
    explicit Reader(MessageBroadcaster& broadcaster);
    ~Reader();
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;
    Cursor cursor;

   private:
    MessageBroadcaster& broadcaster_;
  };

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Message> latest_;      ///< Guarded by mutex_.
  std::vector<uint64_t> versions_;   ///< Guarded by mutex_; 0: nothing published yet.
  bool stopped_ = false;             ///< Guarded by mutex_.
  std::atomic<size_t> readers_{0};   ///< Changed under mutex_ (WaitForNoReaders' predicate), read without it.
};

}  // namespace fwslam
