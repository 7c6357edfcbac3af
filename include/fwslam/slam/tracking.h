#pragma once
// Tracking (ORB-SLAM3's first thread, run in the caller's thread): a state
// machine over named parts, each frame out of the FrontEnd (System owns it)
// going through:
//  - NOT_INITIALIZED / LOST: MonocularInitializer (two-view reconstruction,
//    full BA, median depth 1); after an atlas was loaded, while the active
//    map is still empty, the Relocalizer first tries every loaded map
//    (UseLoadedMaps) and the map it finds becomes the active one;
//  - OK: FrameTracker: the MotionModel's prediction with a projection search
//    (else the reference keyframe: BoW matching when a KeyFrameDatabase is
//    given, else a projection search from the last pose), then the local map;
//    a motion-only BA each time, with the stabilizer's rotation prior;
//    KeyFrameInserter: ORB-SLAM3's monocular keyframe policy;
//  - RECENTLY_LOST, for recently_lost_seconds: Relocalizer first (with a
//    database), then the reference keyframe and the local map with wider
//    windows from the coasting pose;
//  - localization-only mode (SetLocalizationOnly): no initialization and no
//    keyframe; lost, the pose comes from VisualOdometry and each frame tries
//    to relocalize;
//  - LOST: recovery by a new map in the Atlas (a map with fewer than
//    reset_max_keyframes keyframes is discarded instead, its keyframes leave
//    the database), then NOT_INITIALIZED again;
//  - a map merge (LoopClosing's MapMerging) switches the active map to the
//    one that absorbed the tracked map: the next frame follows its last
//    frame's reference keyframe into it (FollowMapCorrection) and tracking
//    goes on, state and motion model kept.
// TrajectoryRecorder keeps every frame's pose relative to its reference keyframe.
// Tracking and mapping work in the virtual (undistorted pinhole) camera; every
// pose that leaves Tracking is the REAL camera's (trajectory_recorder.h).

#include <memory>
#include <mutex>
#include <optional>

#include "fwslam/core/timer.h"
#include "fwslam/map/atlas.h"
#include "fwslam/place_recognition/key_frame_database.h"
#include "fwslam/slam/frame_bow_cache.h"
#include "fwslam/slam/frame_tracker.h"
#include "fwslam/slam/front_end.h"
#include "fwslam/slam/keyframe_inserter.h"
#include "fwslam/slam/mapper_interfaces.h"
#include "fwslam/slam/monocular_initializer.h"
#include "fwslam/slam/motion_model.h"
#include "fwslam/slam/relocalizer.h"
#include "fwslam/slam/scale_monitor.h"
#include "fwslam/slam/slam_options.h"
#include "fwslam/slam/trajectory_recorder.h"
#include "fwslam/slam/visual_odometry.h"

namespace fwslam {

enum class TrackingState { kNotInitialized, kOk, kRecentlyLost, kLost };
const char* ToString(TrackingState state);

/// The outcome for one frame that left the front-end.
struct TrackedFrame {
  int index = 0;           ///< Frame number in push order.
  double timestamp = 0.0;  ///< Seconds.
  TrackingState state = TrackingState::kNotInitialized;
  std::optional<SE3> T_c_w;  ///< Real camera pose when tracked.
  std::optional<MapId> map;  ///< The map it was tracked in, when tracked.
  StageTimes times;          ///< preprocess, extract, track (ms).
  bool relocalized = false;  ///< Tracked by relocalization in this frame.
  int num_features = 0;      ///< ORB keypoints extracted.
  int num_map_matches = 0;   ///< Keypoints matched to map points after the last pose optimization.
  /// The stabilizer's measured inter-frame rotation served as the motion
  /// model's rotation and as a prior of the pose optimization.
  bool rotation_prior_used = false;
  /// Localization-only mode, the map out of view: the pose is visual
  /// odometry from the last frames (VisualOdometry), not a match to the map.
  bool from_odometry = false;
  /// Flapping frequency the stabilizer used for this frame (Hz); 0 when it
  /// detected none or is off.
  double flapping_hz = 0.0;
  size_t map_keyframes = 0;  ///< Active map size after this frame.
  size_t map_points = 0;
  /// The scale self-check of the keyframe this frame became (none when it
  /// made none or the map's history is shorter than two windows).
  std::optional<ScaleCheck> scale_check;
};

class Tracking {
 public:
  /// `mapper` must outlive this. `database` (shared with LocalMapping, which
  /// fills it; thread-safe on its own) enables BoW reference tracking and
  /// relocalization; null runs without place recognition.
  Tracking(const SystemSettings& settings, std::shared_ptr<Atlas> atlas, KeyFrameMapper& mapper,
           std::shared_ptr<KeyFrameDatabase> database = nullptr);

  /// Tracks one frame out of the front-end.
  TrackedFrame Track(ExtractedFrame extracted);

  TrackingState State() const { return state_; }
  const TrajectoryRecorder& Trajectory() const { return recorder_; }
  /// Number of times a map was initialized (1 for a run that never lost track).
  int NumInitializations() const { return num_initializations_; }
  /// Index of the first frame tracked after the first initialization (-1 if none).
  int FirstTrackedIndex() const { return first_tracked_index_; }
  const StageStatistics& Statistics() const { return stats_; }
  /// A live camera's frames are falling behind (System sets it before each
  /// frame): keyframes are then made at TrackingOptions::behind_camera_ref_ratio.
  void SetBehindCamera(bool behind) { keyframe_inserter_.SetBehindCamera(behind); }
  /// The Atlas holds maps loaded from a file (System::LoadAtlas): until the
  /// empty active map initializes, each frame first tries to relocalize into
  /// any of them. Needs a database holding their keyframes.
  void UseLoadedMaps() { relocalize_into_loaded_maps_ = relocalizer_.has_value(); }
  /// Localization-only mode (ORB-SLAM3's ActivateLocalizationMode): tracking
  /// against the maps there are, adding and changing nothing (no keyframe, no
  /// initialization, no point counter); where the map is out of view the pose
  /// is VisualOdometry's until relocalization finds the map again.
  void SetLocalizationOnly(bool on);
  bool LocalizationOnly() const { return localization_only_; }
  /// Successful relocalizations so far.
  int NumRelocalizations() const { return num_relocalizations_; }
  /// Scale collapses the self-check found so far, in order.
  const std::vector<ScaleCollapse>& ScaleCollapses() const { return scale_collapses_; }
  /// Relocalizer::AttemptStatistics / SuccessStatistics (empty without a database).
  StageStatistics RelocalizationAttemptStatistics() const;
  StageStatistics RelocalizationStatistics() const;

 private:
  /// What the state machine's step did with the frame.
  struct Step {
    bool tracked = false;
    bool initialized_now = false;
    bool relocalized = false;
    bool odometry = false;
  };
  Frame MakeFrame(const PreprocessedFrame& input, FrameFeatures features);
  /// The active map's UpdateMutex, locked, for the map still active once held.
  std::unique_lock<std::mutex> LockActiveMap() const;
  /// The motion-only BA's prior for the current frame: the stabilizer's
  /// measured rotation from the last frame, when there is one.
  RotationPrior CurrentRotationPrior() const;
  Step Initialize(Frame& frame, size_t record);
  Step TrackAgainstMap(Frame& frame, const RotationPrior& prior);
  /// UseLoadedMaps: relocalizes the frame into any non-empty map; on success
  /// that map becomes active (the empty one is dropped) and tracking goes on
  /// from the frame's pose.
  std::optional<Step> RelocalizeIntoLoadedMaps(Frame& frame);
  /// Localization-only mode, the map lost: the frame's pose from VisualOdometry.
  Step TrackByOdometry(Frame& frame);
  /// Makes a keyframe if the policy asks for one, then follows a loop
  /// correction that landed meanwhile (deterministic mode maps inline).
  /// Returns the new keyframe, if one was made.
  std::shared_ptr<KeyFrame> InsertKeyFrameIfNeeded(Frame& frame);
  /// The scale self-check on a new keyframe; a collapse is recorded and, in a
  /// young map, drops the map (then returns true: the frame is not tracked).
  bool CheckScale(const KeyFrame& keyframe, int frame_index, TrackedFrame* result);
  /// The record's pose, or the coasting pose while recently lost.
  void RecordFrame(Frame& frame, size_t record, bool tracked, TrackedFrame* result);
  void KeepAsLastFrame(Frame frame, size_t record, int index, bool tracked);
  /// The virtual camera's rotation from the last frame to `input`, measured by
  /// the stabilizer, when the setting is on, the fit succeeded and the last
  /// frame is the previous one and was tracked.
  std::optional<Mat3> MeasuredRotationFromLastFrame(const PreprocessedFrame& input) const;
  /// After a loop correction (the active map's BigChangeCount() moved since
  /// the last call) or a merge (the active map absorbed the map of the last
  /// call) a pose computed before it is stale: `frame` is re-posed
  /// from `reference` (corrected with the map) by the offset it had, and the
  /// motion model's translation scales as the offset did. No-op otherwise or
  /// without a reference.
  void FollowMapCorrection(Frame& frame, const std::shared_ptr<KeyFrame>& reference, const KeyFrameOffset& offset);
  /// A lost map: dropped when `drop` or too small to keep, else kept in the
  /// Atlas beside the new one; initialization starts again.
  void HandleLost(double timestamp, bool drop = false);

  const TrackingOptions options_;
  const std::shared_ptr<const CameraModel> camera_;
  const bool deterministic_;
  const bool use_stabilizer_rotation_prior_;
  std::shared_ptr<Atlas> atlas_;
  std::shared_ptr<KeyFrameDatabase> database_;  ///< Null without vocabulary; guarded by its own mutex.

  // The parts (all used by the caller's thread only).
  TrajectoryRecorder recorder_;
  MonocularInitializer initializer_;  ///< Writes recorder_'s records of the frames it registers.
  FrameTracker frame_tracker_;
  std::optional<Relocalizer> relocalizer_;  ///< With a database only.
  std::optional<FrameBowCache> frame_bow_;  ///< With a database only.
  KeyFrameInserter keyframe_inserter_;
  MotionModel motion_model_;
  VisualOdometry odometry_;
  ScaleMonitor scale_monitor_;

  // State machine (caller's thread only).
  TrackingState state_ = TrackingState::kNotInitialized;
  uint64_t next_frame_id_ = 0;
  std::optional<Frame> last_frame_;
  int last_frame_index_ = -1;     ///< Input index of last_frame_ when it was tracked; else -1.
  std::shared_ptr<KeyFrame> reference_keyframe_;
  /// last_frame_'s reference keyframe and pose relative to it (null when it was not tracked).
  std::shared_ptr<KeyFrame> last_frame_reference_;
  KeyFrameOffset last_frame_offset_;
  MapId big_change_map_;  ///< The map big_changes_seen_ counts for.
  int big_changes_seen_ = 0;
  double lost_since_ = 0.0;
  bool relocalize_into_loaded_maps_ = false;
  bool localization_only_ = false;

  int num_initializations_ = 0;
  int first_tracked_index_ = -1;
  int num_relocalizations_ = 0;
  double map_initialized_at_ = 0.0;  ///< Timestamp of the active map's initialization, s.
  std::vector<ScaleCollapse> scale_collapses_;
  StageStatistics stats_;
};

}  // namespace fwslam
