#pragma once
// Tracking (ORB-SLAM3's first thread, run in the caller's thread):
// GrabImageMonocular pushes the image through the preprocessing chain
// (stabilizer -> enhancer; the stabilizer has a look-ahead, so frames come out
// delayed and Flush() drains them), extracts ORB features on the stabilized
// virtual-camera image within its valid mask (System.pipelinePreprocessing and
// System.pipelineExtraction: each stage in a thread of its own, one frame
// ahead), and tracks the frame:
//  - NOT_INITIALIZED: two-view monocular initialization (TwoViewReconstruction,
//    median depth 1, full BA);
//  - OK: constant-velocity motion model with a projection search (else the
//    reference keyframe: by bag-of-words matching when a KeyFrameDatabase is
//    given, falling back to a projection search from the last pose), then the
//    local map (covisible keyframes and their points), motion-only BA each
//    time; keyframe insertion by ORB-SLAM3's monocular policy;
//  - RECENTLY_LOST, for recently_lost_seconds: with a database, relocalization
//    first (tracking_relocalization.cc: BoW candidates of the active map, EPnP
//    RANSAC, motion-only BA, projection search of the candidate's local map,
//    >= reloc_min_inliers), then, as without one, the reference keyframe and
//    the local map with wider windows from the coasting pose;
//  - LOST: recovery by a new map in the Atlas (the ORB-SLAM3 way; a map with
//    fewer than reset_max_keyframes keyframes is discarded instead, and its
//    keyframes leave the database), then NOT_INITIALIZED again.
// Tracking and mapping work in the virtual (undistorted pinhole) camera; every
// pose that leaves Tracking is the REAL camera's: T_real_w = T_real_virtual T_virtual_w
// with T_real_virtual = [R_virtual_real^T | 0] (video_stabilizer.h). With the
// stabilizer off the raw image is used and keypoints are undistorted through
// the lens model, so both paths are exact.

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "fwslam/core/one_ahead_stage.h"
#include "fwslam/core/timer.h"
#include "fwslam/features/orb_extractor.h"
#include "fwslam/geometry/two_view_reconstruction.h"
#include "fwslam/map/atlas.h"
#include "fwslam/matching/orb_matcher.h"
#include "fwslam/place_recognition/bow_matcher.h"
#include "fwslam/place_recognition/key_frame_database.h"
#include "fwslam/preprocess/preprocessing_stage.h"
#include "fwslam/slam/local_mapping.h"
#include "fwslam/slam/slam_options.h"

namespace fwslam {

enum class TrackingState { kNotInitialized, kOk, kRecentlyLost, kLost };
const char* ToString(TrackingState state);

/// The outcome for one frame that left the preprocessing chain.
struct TrackedFrame {
  int index = 0;           ///< Frame number in push order.
  double timestamp = 0.0;  ///< Seconds.
  TrackingState state = TrackingState::kNotInitialized;
  std::optional<SE3> T_c_w;  ///< Real camera pose when tracked.
  StageTimes times;          ///< preprocess, extract, track (ms).
  bool relocalized = false;  ///< Tracked by relocalization in this frame.
  int num_features = 0;      ///< ORB keypoints extracted.
  int num_map_matches = 0;   ///< Keypoints matched to map points after the last pose optimization.
  /// The stabilizer's measured inter-frame rotation served as the motion
  /// model's rotation and as a prior of the pose optimization.
  bool rotation_prior_used = false;
  /// Flapping frequency the stabilizer used for this frame (Hz); 0 when it
  /// detected none or is off.
  double flapping_hz = 0.0;
  size_t map_keyframes = 0;  ///< Active map size after this frame.
  size_t map_points = 0;
};

/// Per-frame trajectory record: the pose relative to a reference keyframe, so
/// later map optimization moves the frame with its keyframe (as ORB-SLAM3 does).
struct FrameRecord {
  double timestamp = 0.0;
  bool tracked = false;
  MapId map;
  std::shared_ptr<KeyFrame> reference;  ///< Keeps an erased keyframe's pose chain alive.
  KeyFrameOffset offset;                ///< Virtual camera from reference keyframe.
  Mat3 R_virtual_real = Mat3::Identity();
};

/// Sees every frame as it leaves the preprocessing chain, before ORB
/// extraction (e.g. to save the stabilized + enhanced frames). Runs in the
/// tracking thread; it must not throw.
using PreprocessedFrameObserver = std::function<void(const PreprocessedFrame&)>;

class Tracking {
 public:
  /// `local_mapping` must outlive this object. `database` (shared with
  /// LocalMapping, which fills it; thread-safe on its own) enables BoW
  /// reference tracking and relocalization; null runs without place recognition.
  Tracking(const SystemSettings& settings, std::shared_ptr<Atlas> atlas, LocalMapping& local_mapping,
           std::shared_ptr<KeyFrameDatabase> database = nullptr);

  /// Pushes one image (grey or BGR) and tracks the frames that become ready.
  std::vector<TrackedFrame> GrabImageMonocular(const cv::Mat& image, double timestamp);
  /// Tracks the frames still held back by the stabilizer's look-ahead.
  std::vector<TrackedFrame> Flush();

  TrackingState State() const { return state_; }
  const std::vector<FrameRecord>& Records() const { return records_; }
  /// Real-camera correction of each keyframe's source frame, by keyframe id.
  const std::map<KeyFrameId, Mat3>& KeyFrameCorrections() const { return keyframe_corrections_; }
  /// Number of times a map was initialized (1 for a run that never lost track).
  int NumInitializations() const { return num_initializations_; }
  /// Index of the first frame tracked after the first initialization (-1 if none).
  int FirstTrackedIndex() const { return first_tracked_index_; }
  const StageStatistics& Statistics() const { return stats_; }
  void SetPreprocessedFrameObserver(PreprocessedFrameObserver observer) { observer_ = std::move(observer); }
  /// A live camera's frames are falling behind (System sets it before each
  /// frame): keyframes are then made at TrackingOptions::behind_camera_ref_ratio.
  void SetBehindCamera(bool behind) { behind_camera_ = behind; }
  /// Successful relocalizations so far.
  int NumRelocalizations() const { return num_relocalizations_; }
  /// Times of every relocalization attempt on a frame with features (query =
  /// BoW + candidates + BoW matching, pnp, optimize = motion-only BA +
  /// projection searches, total), ms.
  const StageStatistics& RelocalizationAttemptStatistics() const { return reloc_attempt_stats_; }
  /// The same stages, successful relocalizations only.
  const StageStatistics& RelocalizationStatistics() const { return reloc_success_stats_; }

 private:
  /// A frame out of the front-end with its ORB features (the extraction
  /// stage's item: it fills features and extract_ms).
  struct ExtractedFrame {
    PreprocessedFrame input;
    FrameFeatures features;
    std::optional<double> preprocess_ms;  ///< The front-end push that released it (none: a flush).
    double extract_ms = 0.0;
  };
  ExtractedFrame Extract(ExtractedFrame frame);
  /// Extraction of the frames the front-end released, then tracking of the
  /// frames the extraction stage released, appended to `out`.
  void ExtractAndTrack(std::vector<PreprocessedFrame> ready, std::optional<double> preprocess_ms,
                       std::vector<TrackedFrame>* out);
  TrackedFrame Track(ExtractedFrame extracted);
  Frame MakeFrame(const PreprocessedFrame& input, FrameFeatures features);

  // ---- Monocular initialization (tracking_initialization.cc). ----
  void MonocularInitialization(Frame& frame);
  bool CreateInitialMap(Frame& frame, const TwoViewReconstruction::Result& result,
                        const std::vector<int>& matches);
  /// Registers the frames seen between the two initial keyframes against the
  /// new map (motion-only BA from a time-interpolated pose), so the
  /// trajectory starts at the initial frame, not at the second keyframe.
  void RegisterPendingInitFrames(const Map& map, const std::shared_ptr<KeyFrame>& first,
                                 const std::shared_ptr<KeyFrame>& second);

  // ---- Tracking against the map (tracking_map.cc). ----
  bool TrackWithMotionModel(Frame& frame);
  /// BoW matching first when a database exists, else (or if it fails) a
  /// projection search from the last pose with radius_factor.
  bool TrackReferenceKeyFrame(Frame& frame, double radius_factor);
  bool TrackReferenceKeyFrameByBoW(Frame& frame);
  bool TrackLocalMap(Frame& frame, double radius_factor);
  /// Motion-only BA on the frame's matches; drops outliers. Returns inliers.
  /// The current frame gets the stabilizer's rotation prior when there is one.
  int OptimizePose(Frame& frame);
  /// The virtual camera's rotation from the last frame to `input`, measured by
  /// the stabilizer, when the setting is on, the fit succeeded and the last
  /// frame is the previous one and was tracked.
  std::optional<Mat3> MeasuredRotationFromLastFrame(const PreprocessedFrame& input) const;
  /// The constant-velocity prediction T_cur_last, with the measured rotation
  /// in place of the velocity's when there is one (same predicted centre).
  SE3 PredictedMotion() const;
  void UpdateLocalMap(const Frame& frame);
  bool NeedNewKeyFrame(const Frame& frame) const;
  void CreateNewKeyFrame(Frame& frame);
  void HandleLost(double timestamp);
  static void ClearAssociations(Frame& frame);
  /// After a loop correction (the active map's BigChangeCount() moved since
  /// the last call) a pose computed before it is stale: `frame` is re-posed
  /// from `reference` (corrected with the map) by the offset it had, and the
  /// motion model's translation scales as the offset did. No-op otherwise or
  /// without a reference.
  void FollowMapCorrection(Frame& frame, const std::shared_ptr<KeyFrame>& reference, const KeyFrameOffset& offset);

  // ---- Relocalization (tracking_relocalization.cc). ----
  /// The frame's BoW, computed once per frame (requires database_).
  const BowFeatures& FrameBow(const Frame& frame);
  /// Pose of the frame against a keyframe of the active map; on success the
  /// frame holds its pose and matches and reference_keyframe_ is the candidate.
  bool Relocalization(Frame& frame);
  /// Pose and inliers of one candidate (PnP, motion-only BA, projection search).
  int RelocalizeAgainst(Frame& frame, const KeyFrame& candidate, const std::vector<BowMatch>& matches,
                        double* pnp_ms, double* optimize_ms);

  const SystemSettings settings_;
  PreprocessedFrameObserver observer_;  ///< Empty: none.
  std::shared_ptr<Atlas> atlas_;
  LocalMapping& local_mapping_;
  std::shared_ptr<KeyFrameDatabase> database_;  ///< Null without vocabulary; guarded by its own mutex.
  PreprocessingStage preprocessor_;  ///< Its own thread with System.pipelinePreprocessing.
  ORBextractor extractor_;           ///< Used by extraction_'s function only.
  /// Its own thread with System.pipelineExtraction. Declared after
  /// extractor_, which its worker uses, so it is joined before that goes.
  OneAheadStage<ExtractedFrame, ExtractedFrame> extraction_;
  ORBmatcher matcher_;
  TrackingState state_ = TrackingState::kNotInitialized;
  uint64_t next_frame_id_ = 0;

  // Initialization.
  std::optional<Frame> initial_frame_;
  std::vector<Vec2> init_previous_positions_;
  int init_attempt_frames_ = 0;
  int init_match_failures_ = 0;  ///< Consecutive frames with too few matches.
  Mat3 initial_R_virtual_real_ = Mat3::Identity();
  size_t initial_record_index_ = 0;  ///< Index in records_ of the initial frame.
  struct PendingFrame {
    Frame frame;
    size_t record_index;  ///< Its entry in records_.
  };
  std::vector<PendingFrame> pending_init_frames_;  ///< Frames after the initial one, not yet tracked.

  // Tracking state (caller's thread only).
  std::optional<Frame> last_frame_;
  std::optional<SE3> velocity_;  ///< T_cur_last of the last two tracked frames.
  int last_frame_index_ = -1;     ///< Input index of last_frame_ when it was tracked; else -1.
  Mat3 last_R_virtual_real_ = Mat3::Identity();  ///< Stabilizer correction of last_frame_.
  /// R_cur_last of the virtual camera from the stabilizer (see
  /// MeasuredRotationFromLastFrame), valid for the frame prior_frame_id_ only.
  std::optional<Mat3> measured_R_cur_last_;
  FrameId prior_frame_id_;
  std::shared_ptr<KeyFrame> reference_keyframe_;
  /// last_frame_'s reference keyframe and pose relative to it (null when it was not tracked).
  std::shared_ptr<KeyFrame> last_frame_reference_;
  KeyFrameOffset last_frame_offset_;
  MapId big_change_map_;     ///< The map big_changes_seen_ counts for.
  int big_changes_seen_ = 0;
  std::shared_ptr<KeyFrame> last_keyframe_;
  double last_keyframe_time_ = 0.0;
  int last_inliers_ = 0;
  bool behind_camera_ = false;
  double lost_since_ = 0.0;
  std::vector<std::shared_ptr<KeyFrame>> local_keyframes_;
  std::vector<std::shared_ptr<MapPoint>> local_points_;
  Mat3 current_R_virtual_real_ = Mat3::Identity();

  std::vector<FrameRecord> records_;
  std::map<KeyFrameId, Mat3> keyframe_corrections_;
  int num_initializations_ = 0;
  int first_tracked_index_ = -1;
  int current_index_ = 0;
  StageStatistics stats_;

  // Place recognition (caller's thread only).
  std::optional<BowFeatures> frame_bow_;  ///< BoW of frame frame_bow_id_.
  FrameId frame_bow_id_;
  int num_relocalizations_ = 0;
  StageStatistics reloc_attempt_stats_;
  StageStatistics reloc_success_stats_;
};

}  // namespace fwslam
