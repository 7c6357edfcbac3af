#pragma once
// System: the public entry of FW-ORB-SLAM (ORB-SLAM3's System for the
// monocular case). Owns the Atlas, the FrontEnd (preprocessing and ORB
// extraction, each one frame ahead in a thread of its own, fw_preprocess and
// fw_extract, unless System.pipelinePreprocessing / pipelineExtraction are
// off) and the three ORB-SLAM3 threads: Tracking (in the caller's thread),
// LocalMapping and LoopClosing (own threads, fw_mapping and fw_loop, or run
// synchronously in deterministic mode, System.deterministic). Tracking hands
// keyframes to LocalMapping (KeyFrameMapper), LocalMapping hands each
// processed keyframe to LoopClosing (a KeyFrameSink into its queue), and
// LoopClosing pauses LocalMapping during a correction (MapperControl); the
// loop thread also merges the active map into another map of the Atlas when
// they meet (MapMerging, with the Atlas given to LoopClosing).
//
// The settings come from the config module's loader (SystemSettings). The
// vocabulary (Vocabulary/fw_orb_vocab.bin) enables place recognition: System
// then creates one KeyFrameDatabase shared by LocalMapping (adds every
// processed keyframe, erases culled ones), Tracking (BoW reference tracking,
// relocalization; erases a discarded map's keyframes) and LoopClosing (loop
// detection).
// The database guards itself (its own mutex_), so no System lock is involved.
// An empty path runs without place recognition (tests of the geometric core do that).

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "fwslam/core/realtime_pacer.h"
#include "fwslam/core/timer.h"
#include "fwslam/io/trajectory_io.h"
#include "fwslam/map/atlas.h"
#include "fwslam/place_recognition/key_frame_database.h"
#include "fwslam/place_recognition/orb_vocabulary.h"
#include "fwslam/slam/atlas_file.h"
#include "fwslam/slam/front_end.h"
#include "fwslam/slam/local_mapping.h"
#include "fwslam/slam/loop_closing.h"
#include "fwslam/slam/slam_options.h"
#include "fwslam/slam/system_summary.h"
#include "fwslam/slam/tracking.h"

namespace fwslam {

/// Sees every frame as it leaves the preprocessing chain, before it is
/// tracked (e.g. to save the stabilized + enhanced frames). Runs in the
/// caller's thread; it must not throw.
using PreprocessedFrameObserver = std::function<void(const PreprocessedFrame&)>;

/// A frame just tracked, for a live view (System::SetTrackedFrameObserver).
struct TrackedFrameView {
  const PreprocessedFrame& input;  ///< What ORB saw: the stabilized + enhanced image.
  const TrackedFrame& result;
  /// The tracked frame itself (its keypoints and map-point matches after the
  /// last pose optimization); null when the frame was not tracked.
  const Frame* frame = nullptr;
};
/// Sees every frame right after it is tracked, in the caller's thread; it
/// must not throw, and should return quickly (tracking waits for it).
using TrackedFrameObserver = std::function<void(const TrackedFrameView&)>;

class System {
 public:
  /// Throws Error on invalid settings, or Error("<path>: <problem>") when a
  /// non-empty vocabulary path names a missing, truncated or corrupt file.
  System(const std::string& vocabulary_path, const SystemSettings& settings);
  /// Calls Shutdown(), swallowing its error (call Shutdown() to see it).
  ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  /// Tracks one image (grey or BGR, the camera's size) taken at `timestamp`
  /// seconds. Returns the REAL camera pose T_c_w of the frame that left the
  /// preprocessing chain in this call (with the stabilizer's look-ahead that
  /// is an earlier frame), or nothing when no frame left it or it was not tracked.
  /// A frame whose timestamp is not finite or not after the previous frame's
  /// (a camera that repeats or steps back its clock) is not taken: nothing is
  /// returned and Summary().frames_out_of_order counts it. Gaps (dropped
  /// frames) are fine: the motion model scales by the real time step.
  std::optional<SE3> TrackMonocular(const cv::Mat& image, double timestamp);
  /// Tracks the frames the stabilizer still holds, then stops and joins
  /// LocalMapping and LoopClosing (also when tracking those frames throws,
  /// which it then rethrows). Idempotent; TrackMonocular throws after it.
  void Shutdown();

  /// Loads the maps of an atlas file (atlas_file.h) before the first frame:
  /// they join the Atlas with their keyframes in the KeyFrameDatabase, and the
  /// first frames relocalize into any of them (a flight that starts elsewhere
  /// starts a new map). Throws Error("<path>: <problem>") for a missing,
  /// truncated or corrupt file, another format version, a map made with
  /// another vocabulary or another camera, or a call after the first frame.
  void LoadAtlas(const std::string& path);
  /// Writes every map of the Atlas that has keyframes to `path` (atomically).
  /// After Shutdown(), when the threads have stopped changing the maps;
  /// throws Error otherwise, or Error("<path>: <problem>") when it cannot write.
  void SaveAtlas(const std::string& path) const;
  /// ORB-SLAM3's names for Tracking's localization-only mode
  /// (System.localizationOnly); between frames, in the caller's thread.
  void ActivateLocalizationMode() { tracking_->SetLocalizationOnly(true); }
  void DeactivateLocalizationMode() { tracking_->SetLocalizationOnly(false); }
  /// What a map made by this System depends on (its atlas file stores these).
  AtlasFingerprints Fingerprints() const;

  /// Every tracked frame of the active map (T_w_c of the real camera).
  std::vector<StampedPose> GetTrajectory() const;
  std::vector<StampedPose> GetKeyFrameTrajectory() const;
  /// The same for any map of the Atlas (throws Error for an unknown id).
  std::vector<StampedPose> GetTrajectory(MapId map) const;
  std::vector<StampedPose> GetKeyFrameTrajectory(MapId map) const;
  /// The map with the most tracked frames (the active one on a tie, or when
  /// no frame was tracked): the one mono_fw writes as CameraTrajectory.txt.
  MapId MainMapId() const;
  /// io/trajectory_io.h's TUM writer (17 significant digits).
  void SaveTrajectoryTUM(const std::string& path) const;
  void SaveKeyFrameTrajectoryTUM(const std::string& path) const;

  /// Calls `observer` with every frame that leaves the preprocessing chain
  /// (the stabilized + enhanced image ORB sees), in the caller's thread.
  void SetPreprocessedFrameObserver(PreprocessedFrameObserver observer) { observer_ = std::move(observer); }
  /// Calls `observer` with every frame right after it is tracked (a live viewer).
  void SetTrackedFrameObserver(TrackedFrameObserver observer) { tracked_observer_ = std::move(observer); }

  TrackingState GetTrackingState() const { return tracking_->State(); }
  /// Frames pushed so far.
  int NumFramesPushed() const { return frames_pushed_; }
  /// The outcome of every frame that left the preprocessing chain so far, in
  /// order (Shutdown adds the frames the stabilizer held back).
  const std::vector<TrackedFrame>& GetTrackedFrames() const { return tracked_frames_; }
  /// The figures of the run so far (copies; safe while the threads run).
  SystemSummary Summary() const;
  /// The active map's keyframes and valid points.
  MapSnapshot ActiveMapSnapshot() const;
  /// The same of any map (throws Error for an unknown id).
  MapSnapshot Snapshot(MapId map) const;
  /// A map's keyframes with their spanning-tree, loop and covisibility edges
  /// (those of at least `min_covisibility_weight` shared points) and its
  /// points (throws Error for an unknown id). Reads the Atlas and the map
  /// under their own mutexes only, so another thread (a viewer) may call it
  /// while the System runs.
  MapGraphSnapshot MapGraph(MapId map, int min_covisibility_weight) const;

  /// Null when constructed without a vocabulary.
  const std::shared_ptr<const OrbVocabulary>& GetVocabulary() const { return vocabulary_; }
  /// Null when constructed without a vocabulary.
  const std::shared_ptr<KeyFrameDatabase>& GetKeyFrameDatabase() const { return database_; }
  /// Every frame's record (its reference keyframe by id and its offset).
  const TrajectoryRecorder& GetTrajectoryRecorder() const { return tracking_->Trajectory(); }
  /// The maps themselves, for tests and tools that inspect them; reporting
  /// uses Summary() and ActiveMapSnapshot(). Guarded by the maps' own mutexes.
  const Atlas& GetAtlas() const { return *atlas_; }

 private:
  const SystemSettings settings_;
  std::shared_ptr<const OrbVocabulary> vocabulary_;
  std::shared_ptr<KeyFrameDatabase> database_;  ///< Thread-safe (KeyFrameDatabase::mutex_); null without vocabulary.
  std::shared_ptr<Atlas> atlas_;
  /// LocalMapping hands its keyframes to loop_closing_ (declared after it, so
  /// destroyed first: both threads are joined by Shutdown before that).
  std::unique_ptr<LocalMapping> local_mapping_;
  std::unique_ptr<LoopClosing> loop_closing_;  ///< Pauses local_mapping_ during a correction.
  std::unique_ptr<Tracking> tracking_;
  std::unique_ptr<FrontEnd> front_end_;
  PreprocessedFrameObserver observer_;  ///< Empty: none.
  TrackedFrameObserver tracked_observer_;  ///< Empty: none.
  bool shut_down_ = false;
  int frames_pushed_ = 0;
  std::optional<double> last_timestamp_;  ///< Of the last frame taken (caller's thread).
  size_t frames_out_of_order_ = 0;        ///< Frames refused for their timestamp.
  /// System.liveCamera, threaded: whether the frames fall behind the camera,
  /// on the wall clock clock_ (both used by the caller's thread only).
  LatenessMonitor camera_lateness_{kBehindCameraEnterMs, kBehindCameraLeaveMs};
  static constexpr double kBehindCameraEnterMs = 100.0;  ///< 3 frames at 30 FPS.
  static constexpr double kBehindCameraLeaveMs = 33.0;
  Timer clock_;
  std::vector<TrackedFrame> tracked_frames_;

  /// Tracks the frames the front-end released, in order.
  std::optional<SE3> TrackReleased(std::vector<ExtractedFrame> frames);
};

}  // namespace fwslam
