#pragma once
// VisualOdometry: Tracking's pose where the map is out of view in
// localization-only mode (ORB-SLAM3's "visual odometry" state), when no map
// point can be matched and nothing may be added to the map.
//  - Rotation: the stabilizer's measured inter-frame rotation when there is
//    one (its flow fit over the whole image), else the rotation of the
//    essential matrix of the last frame's keypoints matched to the current
//    frame's in a window (ORBmatcher::SearchForInitialization,
//    cv::findEssentialMat in RANSAC, cv::recoverPose, the virtual pinhole
//    camera), else the motion model's.
//  - Translation: a monocular pair has no scale, and the direction of a
//    low-parallax pair under flapping is noise (measured: it turned a 30-frame
//    stretch around), so the camera centre moves on with the mean velocity,
//    in the world, of the last frames tracked in the map (Observe), a
//    steadier estimate than the last frame-to-frame step.
// Tracking thread only.

#include <deque>
#include <optional>

#include "fwslam/core/types.h"
#include "fwslam/map/frame.h"
#include "fwslam/matching/orb_matcher.h"

namespace fwslam {

struct VisualOdometryOptions {
  double search_window_px = 60.0;  ///< Window of the frame-to-frame keypoint search.
  int min_matches = 30;            ///< Fewer: no essential matrix.
  double ransac_threshold_px = 1.5;
  /// The velocity is the mean over the frames tracked in the map in the last
  /// this many seconds (half a second: several wing beats at 6-10 Hz).
  double velocity_window_s = 0.5;
};

class VisualOdometry {
 public:
  VisualOdometry(const VisualOdometryOptions& options, const ORBmatcherOptions& matcher)
      : options_(options), matcher_(matcher) {}

  /// A frame tracked in the map, at `timestamp` with pose T_c_w.
  void Observe(double timestamp, const SE3& T_c_w);
  /// Forgets the observed frames (a new map, a relocalization elsewhere).
  void Reset() { history_.clear(); }

  /// The current frame's T_c_w from the last frame's pose; `measured_R_cur_last`
  /// is the stabilizer's rotation (none: not measured), `predicted_R_cur_last`
  /// the motion model's (none: no motion model).
  SE3 Estimate(const Frame& last, const Frame& current, const std::optional<Mat3>& measured_R_cur_last,
               const std::optional<Mat3>& predicted_R_cur_last) const;

 private:
  /// R_cur_last of the essential matrix of the pair, when it has enough inliers.
  std::optional<Mat3> PairRotation(const Frame& last, const Frame& current) const;
  /// Mean camera-centre velocity over the window, world frame (zero without two frames).
  Vec3 MeanVelocity() const;

  struct Observation {
    double timestamp;
    Vec3 centre_w;
  };
  VisualOdometryOptions options_;
  ORBmatcher matcher_;
  std::deque<Observation> history_;
};

}  // namespace fwslam
