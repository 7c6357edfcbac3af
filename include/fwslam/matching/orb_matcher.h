#pragma once
// ORBmatcher: descriptor matching guided by geometry.
//  - SearchByProjection(Frame, local points): local-map tracking;
//  - SearchByProjection(Frame, last Frame): constant-velocity motion model;
//  - Fuse(Map, KeyFrame, points): duplicate fusion in LocalMapping;
//  - SearchForTriangulation(KeyFrame, KeyFrame, F12): new points under the
//    epipolar constraint;
//  - SearchForInitialization(Frame, Frame, ...): window search for the
//    two-view initialization.
// Projection searches look for a point's descriptor among the keypoints near
// its projection, at the pyramid levels its distance predicts, within a radius
// that grows with that level's scale (a keypoint detected at level l is
// localized to about scale(l) pixels). The matcher keeps no state between
// calls: per-call bookkeeping (visibility, predicted level) lives in locals.

#include <array>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "fwslam/core/option_problems.h"
#include "fwslam/core/types.h"
#include "fwslam/map/frame.h"
#include "fwslam/map/key_frame.h"
#include "fwslam/map/map.h"
#include "fwslam/map/map_point.h"

namespace fwslam {

struct ORBmatcherOptions {
  /// Hamming distance (bits of 256) accepted by projection searches with a pose
  /// prior (ORB-SLAM's TH_HIGH); random descriptors are ~128 apart.
  int high_threshold = 100;
  /// Stricter distance where geometry constrains less (fuse, triangulation,
  /// initialization; ORB-SLAM's TH_LOW).
  int low_threshold = 50;
  /// Local-map search: best must be below nn_ratio x second best when both
  /// lie at the same level (a second best at another level is usually the
  /// same corner re-detected at another scale).
  double nn_ratio = 0.8;
  /// Triangulation and initialization: best/second ratio among candidates.
  double pair_nn_ratio = 0.9;
  /// Reject matches whose keypoint-angle change disagrees with the dominant one.
  bool check_orientation = true;
  /// A secondary orientation bin survives if it holds this fraction of the top bin.
  float rotation_secondary_ratio = 0.1f;
  /// Visibility: largest angle (degrees) between the viewing ray and the
  /// point's mean normal (beyond it the patch looks too different).
  double max_viewing_angle_deg = 60.0;
  /// Visibility: the point's distance range is widened by these factors
  /// (dimensionless) to allow for its uncertainty.
  double min_distance_margin = 0.8;
  double max_distance_margin = 1.2;
  /// Local-map search base radius (pixels at level 0): frontal views (cosine of
  /// the angle to the normal above frontal_view_cos) need less room than
  /// oblique ones, whose appearance and projection are less certain.
  double frontal_view_cos = 0.998;
  double frontal_radius_px = 2.5;
  double oblique_radius_px = 4.0;
  /// Fuse: chi-square bound (2 dof, 95 %) of the reprojection error in units of
  /// the keypoint's level variance.
  double fuse_chi2 = 5.991;
  /// Triangulation: chi-square bound (1 dof, 95 %) of the point-to-epipolar-line
  /// distance in units of the level variance.
  double epipolar_chi2 = 3.841;
  /// Triangulation: keypoints closer than this (pixels x level scale) to the
  /// epipole are skipped: rays through them are nearly parallel to the baseline.
  double epipole_min_distance_px = 10.0;
  /// Triangulation: the second keyframe's free keypoints are sorted into square
  /// buckets holding this many on average (dimensionless), and a search visits
  /// only the buckets its epipolar band crosses. A few per bucket balances the
  /// empty buckets walked against the spare candidates compared.
  double triangulation_keypoints_per_cell = 2.0;

  /// Ranges and cross-field rules, named by the settings keys
  /// ORBmatcher.<field in camelCase> (config/reference.yaml).
  OptionProblems Problems() const;
  /// Throws Error listing every problem.
  void Check() const;
};

/// Where a map point projects in a frame and at which level it should appear.
struct ProjectedPoint {
  Vec2 px;              ///< Undistorted pixel.
  double distance = 0;  ///< Camera centre to point, metres.
  double view_cos = 1;  ///< Cosine between the viewing ray and the point's normal.
  int predicted_level = 0;
};

struct LocalMapSearchResult {
  int matched = 0;                     ///< New associations made in the frame.
  std::vector<size_t> visible;         ///< Input indices that passed the visibility test.
};

class ORBmatcher {
 public:
  explicit ORBmatcher(const ORBmatcherOptions& options = {});
  const ORBmatcherOptions& Options() const { return options_; }

  /// The visibility test of a point from a camera at T_c_w: in front, inside
  /// the image, within the (widened) distance range and viewing angle.
  std::optional<ProjectedPoint> ProjectIfVisible(const FeatureSet& features, const SE3& T_c_w,
                                                 const MapPoint& point) const;

  /// Local-map tracking: matches `points` (skipping bad ones and those the
  /// frame already holds) to free keypoints of `frame` (pose set) at levels
  /// [predicted - 1, predicted] within radius_factor x base radius x scale.
  LocalMapSearchResult SearchByProjection(Frame& frame, const std::vector<std::shared_ptr<MapPoint>>& points,
                                          double radius_factor) const;

  /// Constant-velocity model (monocular): projects the last frame's inlier
  /// points with the current frame's predicted pose and matches them at levels
  /// [last level - 1, last level + 1] within radius_px x scale. Returns the
  /// number of new matches.
  int SearchByProjection(Frame& current, const Frame& last, double radius_px) const;

  /// Duplicate fusion: projects `points` into `keyframe`; where a point finds
  /// a keypoint (low threshold, reprojection chi-square), the point is added
  /// as an observation or, if the keypoint already has a point, the one with
  /// fewer observations is replaced by the other (Map::ReplaceMapPoint).
  /// Returns the number of points fused or added.
  int Fuse(Map& map, const std::shared_ptr<KeyFrame>& keyframe,
           const std::vector<std::shared_ptr<MapPoint>>& points, double radius_factor) const;

  /// Loop closing: projects `points` into `keyframe` seen from an explicit
  /// pose T_c_w (the keyframe's pose in the loop side's world, from the loop's
  /// Sim(3)) and matches them, within radius_factor x the level's scale and
  /// the low Hamming threshold, to keypoints whose entry in `matches` is still
  /// null. `matches` has one entry per keypoint; points already in it are
  /// skipped. Returns the number of entries filled. `tracking_thresholds`:
  /// local-map tracking's thresholds instead of the low Hamming threshold
  /// (the high one with the nearest/second ratio at the same level), for a
  /// pose predicted as well as Tracking's motion model predicts a frame: blur
  /// and viewpoint change push true matches past the low one (jittered test
  /// circle: 41 of 153 visible points matched, 9 of 98 with the low one).
  int SearchByProjection(const KeyFrame& keyframe, const SE3& T_c_w,
                         const std::vector<std::shared_ptr<MapPoint>>& points, double radius_factor,
                         std::vector<std::shared_ptr<MapPoint>>* matches, bool tracking_thresholds = false) const;

  /// Pairs (index in kf1, index in kf2) of keypoints without a map point in
  /// either keyframe that satisfy the epipolar constraint x1^T F12 x2 = 0
  /// (undistorted pixels), one-to-one, by increasing index in kf1. Candidates
  /// lie on the part of the epipolar line where the point would be in front of
  /// both cameras (EpipolarSegmentOfRay), extended at its ends by the band's
  /// half-width of the candidate's level; elsewhere a match could only give a
  /// point behind a camera, and such look-alikes are no competitors in the
  /// ratio test either. Only the keypoints in buckets along each band are
  /// compared, which gives the same pairs as comparing every free keypoint of kf2.
  std::vector<std::pair<size_t, size_t>> SearchForTriangulation(const KeyFrame& kf1, const KeyFrame& kf2,
                                                                const Mat3& F12) const;

  /// Two-view initialization: for each level-0 keypoint i of `first`, searches
  /// level-0 keypoints of `second` within window_px of previous_positions[i]
  /// (updated to the match). Returns, per keypoint of `first`, the index in
  /// `second` or -1; one-to-one.
  std::vector<int> SearchForInitialization(const Frame& first, const Frame& second,
                                           std::vector<Vec2>* previous_positions, double window_px) const;

  /// Fundamental matrix with x1^T F12 x2 = 0 from the keyframes' poses and intrinsics.
  static Mat3 ComputeF12(const KeyFrame& kf1, const KeyFrame& kf2);

 private:
  /// Indices (into `angle_differences`' match list) rejected by the rotation check.
  std::vector<int> RejectedByOrientation(const std::vector<float>& angle_differences) const;

  ORBmatcherOptions options_;
};

}  // namespace fwslam
