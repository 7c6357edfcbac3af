#pragma once
// Viewer: mono_fw's live web viewer (--viewer [HOST:]PORT). A page served by
// ViewerServer shows the maps in 3D (three.js) and the current frame with its
// matched keypoints; the stream is made from System's read-only views so that
// it never slows tracking:
//  - OnTrackedFrame runs in the caller's (tracking) thread after each frame
//    (System::SetTrackedFrameObserver). With no page open it keeps a few
//    numbers and returns; with one, at most frame_rate_hz times a second it
//    also copies the matched keypoints and hands the frame (image headers,
//    no pixels copied) to the producer thread through a one-slot mailbox
//    that a newer frame overwrites, and at most map_rate_hz times a second it
//    reads System::Summary() for the counters. It never waits for the
//    producer and makes no system call: the mailbox is taken with try_lock
//    (a frame that finds it busy is dropped, counted in
//    ViewerStatistics::frames_dropped) and not signalled; the producer looks
//    at it at the frame rate.
//  - The producer thread fw_viewer (niced below tracking) downscales the image and encodes it as
//    JPEG, reads the maps (System::MapGraph, under the maps' own mutexes) at
//    most map_rate_hz times a second while a page is open, and publishes the
//    messages (viewer_messages.h) to the MessageBroadcaster, from which every
//    page takes the newest one when it is ready: a slow page misses updates,
//    nobody waits for it.
// Lifetime: the System must outlive the Viewer (or Stop() it first).

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/timer.h"
#include "fwslam/slam/system.h"
#include "fwslam/viewer/message_broadcaster.h"
#include "fwslam/viewer/viewer_address.h"
#include "fwslam/viewer/viewer_messages.h"
#include "fwslam/viewer/viewer_server.h"

namespace fwslam {

struct ViewerOptions {
  ViewerAddress address;
  double frame_rate_hz = 10.0;        ///< Frame messages per second at most.
  double map_rate_hz = 2.0;           ///< Map messages per second at most.
  int image_width = 480;              ///< The frame's JPEG is at most this wide, pixels.
  int jpeg_quality = 80;              ///< 0-100.
  /// Covisibility edges sent: keyframes sharing at least this many points
  /// (fewer edges would clutter the view; ORB-SLAM3's viewer draws 100).
  int min_covisibility_weight = 30;
  /// Throws Error naming the bad field.
  void Check() const;
};

/// What the viewer cost and sent.
struct ViewerStatistics {
  size_t frames_seen = 0;   ///< OnTrackedFrame calls.
  size_t frames_sent = 0;   ///< Frame messages published.
  size_t maps_sent = 0;     ///< Map messages published.
  size_t frames_dropped = 0;  ///< Frames due that found the mailbox busy.
  /// Per frame, in the caller's thread: "observe" (every call),
  /// "observe_open" (the calls while a page was open) and "summary" (the
  /// System::Summary() calls among them), ms.
  StageStatistics caller;
  /// Per message, in the producer thread: "frame" and "map" (read, encode,
  /// publish), ms.
  StageStatistics producer;
};

class Viewer {
 public:
  /// Binds (throws Error from ViewerServer, or for bad options) and starts
  /// the server and the producer thread.
  Viewer(const ViewerOptions& options, const System& system);
  /// Stop().
  ~Viewer();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  std::string Url() const { return server_.Url(); }
  /// Whether a page is open now.
  bool PageOpen() const { return broadcaster_.Readers() > 0; }
  /// In the caller's thread, after each tracked frame (see above).
  void OnTrackedFrame(const TrackedFrameView& view);
  /// After System::Shutdown(), in the caller's thread: publishes the final
  /// maps and a last frame message whose "run" is `outcome` ("finished", or
  /// why the run stopped), and stops the periodic map updates (the final map
  /// stays, for pages opened during a hold). Returns when they are published.
  void Finish(const std::string& outcome);
  /// Ends the streams and the threads. Idempotent.
  void Stop();
  /// A copy; in the caller's thread (the one calling OnTrackedFrame).
  ViewerStatistics Statistics() const;

 private:
  /// A frame on its way to the producer: numbers and image headers only.
  struct FrameJob {
    ViewerFrameState state;
    cv::Mat image;  ///< The preprocessed grey image (shared, not copied).
    std::vector<cv::Point2f> keypoints;  ///< Matched keypoints, image pixels.
  };

  void Produce();
  void PublishFrame(FrameJob job);
  void PublishMaps();
  /// Frames per second over the recent calls.
  double RecentFps() const;

  const ViewerOptions options_;
  const System& system_;
  MessageBroadcaster broadcaster_;
  ViewerServer server_;

  // Caller's thread only.
  Timer clock_;
  double last_frame_sent_ms_ = -1e9;
  double last_summary_ms_ = -1e9;
  std::vector<double> recent_ms_;  ///< Ring of the last call times.
  size_t recent_next_ = 0;
  FrameJob last_;                  ///< The last frame seen (no keypoints unless sent).
  size_t loops_ = 0, merges_ = 0, maps_ = 0;
  int initializations_ = 0, relocalizations_ = 0;
  size_t frames_seen_ = 0;
  size_t frames_dropped_ = 0;
  StageStatistics caller_statistics_;

  /// The mailbox's: the caller only try_locks it.
  mutable std::mutex mutex_;
  std::condition_variable wake_;      ///< Producer: finish or stop (frames: its timed wait).
  std::condition_variable finished_;  ///< Finish(): the producer published the last messages.
  std::optional<FrameJob> pending_;   ///< Guarded by mutex_.
  std::optional<FrameJob> finish_;    ///< Guarded by mutex_: the last frame, on Finish().
  bool finish_done_ = false;          ///< Guarded by mutex_.
  bool stop_ = false;                 ///< Guarded by mutex_.
  mutable std::mutex statistics_mutex_;
  ViewerStatistics statistics_;       ///< The producer's part; guarded by statistics_mutex_.
  std::thread producer_;              ///< fw_viewer.
  bool stopped_ = false;              ///< Stop() ran (caller's thread).

  // Producer thread only.
  /// Other maps change rarely: their graphs are kept, keyed by id and sizes.
  struct CachedMap {
    uint64_t id = 0;
    size_t keyframes = 0;
    size_t points = 0;
    MapGraphSnapshot graph;
  };
  std::vector<CachedMap> cached_maps_;
};

}  // namespace fwslam
