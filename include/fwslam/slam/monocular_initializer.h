#pragma once
// MonocularInitializer: the first map from two frames. An initial frame is
// kept while later frames are matched to it (SearchForInitialization within
// init_window_px, the window following the matches); once enough match,
// TwoViewReconstruction selects a homography or fundamental model and
// triangulates (a plane's ambiguous homography is retried with the epipolar
// model); the initial map (two keyframes, their points) gets a full BA and
// the scale that puts the first keyframe's median depth at 1. The frames seen
// between the two keyframes are then registered against the new map, so the
// trajectory starts at the initial frame. A frame with too few features, too
// many failed frames in a row or an initial frame kept too long restart the
// search from the current frame. Tracking thread only.

#include <memory>
#include <optional>
#include <vector>

#include "fwslam/geometry/two_view_reconstruction.h"
#include "fwslam/map/atlas.h"
#include "fwslam/map/frame.h"
#include "fwslam/matching/orb_matcher.h"
#include "fwslam/slam/slam_options.h"
#include "fwslam/slam/trajectory_recorder.h"

namespace fwslam {

/// A new map's two keyframes.
struct InitialMap {
  std::shared_ptr<Map> map;
  std::shared_ptr<KeyFrame> first;
  std::shared_ptr<KeyFrame> second;
};

class MonocularInitializer {
 public:
  struct Options {
    TrackingOptions tracking;
    ORBmatcherOptions matcher;
    int seed = 0;                     ///< System.seed (the reconstruction's RANSAC).
    int covisibility_min_weight = 15; ///< LocalMapping's, for the two keyframes' connections.
    int ba_threads = 1;               ///< Threads of the initial full BA.
  };
  /// The map is created in `atlas`; the records of the frames it registers
  /// are marked tracked in `recorder`. Both must outlive this.
  MonocularInitializer(const Options& options, std::shared_ptr<Atlas> atlas, TrajectoryRecorder& recorder);

  /// One more frame (and its record's index in the recorder). Returns the new
  /// map when it was made: the frame then holds the second keyframe's pose
  /// and matches.
  std::optional<InitialMap> Initialize(Frame& frame, size_t record_index);
  /// Forgets the initial frame (after tracking was lost).
  void Reset() { initial_frame_.reset(); }

 private:
  void RestartFrom(const Frame& candidate, size_t record_index);
  std::optional<InitialMap> CreateInitialMap(Frame& frame, const TwoViewReconstruction::Result& result,
                                             const std::vector<int>& matches);
  /// Registers the frames seen between the two initial keyframes against the
  /// new map (motion-only BA from a time-interpolated pose).
  void RegisterPendingFrames(const Map& map, const std::shared_ptr<KeyFrame>& first,
                             const std::shared_ptr<KeyFrame>& second);

  const Options options_;
  const std::shared_ptr<Atlas> atlas_;
  TrajectoryRecorder& recorder_;
  ORBmatcher matcher_;

  std::optional<Frame> initial_frame_;
  std::vector<Vec2> previous_positions_;  ///< Where each initial keypoint was last matched.
  int attempt_frames_ = 0;
  int match_failures_ = 0;  ///< Consecutive frames with too few matches.
  size_t initial_record_index_ = 0;
  struct PendingFrame {
    Frame frame;
    size_t record_index;
  };
  std::vector<PendingFrame> pending_frames_;  ///< Frames after the initial one, not yet tracked.
};

}  // namespace fwslam
