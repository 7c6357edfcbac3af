#pragma once
// Options of the SLAM threads (Tracking, LocalMapping) and the settings a
// System is built from. Defaults follow ORB-SLAM3's monocular values; each
// has its unit and origin. The settings loader (config) fills SystemSettings:
// every field is the settings key <Section>.<field in camelCase>
// (Tracking.refRatio, LocalMapping.localBaMaxKeyframes; config/reference.yaml).
// Each struct's Problems() holds its ranges and cross-field rules, named by
// those keys; Check() throws them.

#include <memory>

#include "fwslam/core/option_problems.h"

#include "fwslam/features/orb_extractor_config.h"
#include "fwslam/geometry/camera_model.h"
#include "fwslam/matching/orb_matcher.h"
#include "fwslam/preprocess/preprocessor.h"
#include "fwslam/slam/system_config.h"

namespace fwslam {

struct TrackingOptions {
  // ---- Monocular initialization ----
  int init_min_features = 100;  ///< Keypoints a frame needs to start or complete initialization.
  /// Initialization matches needed to try a reconstruction (ORB-SLAM: 100 at
  /// level 0; blur leaves fewer, and the reconstruction checks its own support).
  int init_min_matches = 60;
  /// Consecutive frames below init_min_matches before the initial frame is replaced.
  int init_max_match_failures = 3;
  double init_window_px = 100.0;  ///< Search window of the initialization matcher, pixels.
  int init_max_frames = 30;       ///< Frames an initial frame is kept before it is replaced.
  int init_min_map_points = 50;   ///< Points the initial map must keep after its full BA.
  int init_ba_iterations = 20;    ///< LM iterations of the initial full BA.
  /// When the homography is selected but its decomposition is ambiguous (a
  /// plane), retry the same matches with the fundamental model.
  bool init_fundamental_fallback = true;

  // ---- Tracking ----
  /// Motion-model projection search radius, level-0 px (ORB-SLAM mono: 15).
  double motion_model_radius_px = 15.0;
  int motion_model_min_matches = 20;     ///< Below this the search is retried with twice the radius.
  int min_pose_inliers = 10;             ///< Motion-only BA inliers for a frame-to-frame track.
  double reference_radius_factor = 6.0;  ///< Reference-keyframe projection search radius factor (no BoW yet).
  double recovery_reference_radius_factor = 12.0;  ///< Same in RECENTLY_LOST: the coasting pose drifts.
  double local_map_radius_factor = 1.0;            ///< Local-map projection search radius factor.
  double recovered_radius_factor = 3.0;            ///< Same after RECENTLY_LOST, and for the frames
                                                   ///< registered after initialization.
  int local_map_min_inliers = 30;             ///< Inliers after local-map tracking to call a frame tracked.
  size_t max_local_keyframes = 80;            ///< Local-map size cap, keyframes (ORB-SLAM: 80).
  size_t local_neighbours_per_keyframe = 10;  ///< Best covisibles added per local keyframe.
  double recently_lost_seconds = 1.0;         ///< RECENTLY_LOST this long before a new map is started, s.
  int reset_max_keyframes = 5;                ///< A map this small is reset instead of kept when lost.

  // ---- Keyframe insertion (ORB-SLAM3 monocular policy) ----
  double max_keyframe_interval_s = 1.0;  ///< Insert at least this often if tracking weakens, s.
  double ref_ratio = 0.9;                ///< Insert when tracked inliers < ref_ratio x reference's points.
  /// ref_ratio while a live camera's frames fall behind (System.liveCamera):
  /// fewer keyframes, so that the mapper leaves the camera-rate threads the CPU.
  double behind_camera_ref_ratio = 0.7;
  int keyframe_min_inliers = 15;         ///< ... and at least this many inliers remain.

  double pose_sigma_rotation_prior_rad = 0.01;  ///< Std of the stabilizer's rotation prior, rad.

  // ---- Scale self-check (ScaleMonitor, scale_monitor.h; issue #18) ----
  /// Each keyframe compares the last window of this length with the one
  /// before: its speed and its median scene depth, both in map units, s.
  double scale_check_window_s = 2.0;
  /// A collapse: both ratios below 1 - this (or both above its inverse).
  /// Healthy test flights stay within 0.98-1.02 (speed) and 0.93-1.36 (depth)
  /// over 2 s windows; the collapsing one of tests/slam/test_scale.cc shows
  /// 0.41-0.95 and 0.54-0.75.
  double scale_check_max_change = 0.2;
  /// A map found shrinking within this time of its initialization is
  /// dropped and initialization starts again (its geometry is wrong from the
  /// start); an older one, or a growing one (a launch speeds up while it
  /// climbs), is only reported. 0: only report, s.
  double scale_check_reset_within_s = 10.0;

  // ---- Place recognition (only with a vocabulary) ----
  /// Reference-keyframe tracking by BoW: nearest / second-nearest ratio and
  /// matches needed before the pose is optimized (ORB-SLAM: 0.7, 15).
  double bow_reference_nn_ratio = 0.7;
  int bow_reference_min_matches = 15;
  /// Relocalization, per candidate keyframe: BoW ratio and matches needed to
  /// try PnP (ORB-SLAM: 0.75, 15).
  double reloc_nn_ratio = 0.75;
  int reloc_min_bow_matches = 15;
  /// Candidates (best BoW groups first) tried per frame; bounds the cost of a
  /// frame that matches nothing.
  int reloc_max_candidates = 10;
  /// cv::solvePnPRansac (EPnP): iterations and confidence (ORB-SLAM's PnP
  /// RANSAC: 300 iterations, probability 0.99).
  int reloc_pnp_iterations = 300;
  double reloc_pnp_confidence = 0.99;
  /// Inlier bound of the PnP RANSAC, undistorted px: the chi-square 95 % bound
  /// (5.991) at pyramid level 2 of scale 1.2 (sqrt(5.991) x 1.44 ~ 3.5 px).
  double reloc_pnp_reprojection_px = 3.5;
  int reloc_pnp_min_inliers = 10;  ///< PnP inliers to keep a candidate (ORB-SLAM: 10).
  /// Motion-only BA inliers below which the candidate is dropped at once (ORB-SLAM: 10).
  int reloc_min_optimized_inliers = 10;
  /// Inliers after optimization to accept a relocalization (ORB-SLAM: 50).
  int reloc_min_inliers = 50;
  /// Projection search of the candidate's local map: a wide pass (radius
  /// factor of the local-map search; ORB-SLAM: 10 px) and, when it ends with
  /// more than reloc_refine_min_inliers but too few, a narrow one (ORB-SLAM: 3 px).
  double reloc_search_radius_factor = 3.0;
  double reloc_refine_radius_factor = 1.0;
  int reloc_refine_min_inliers = 30;
  OptionProblems Problems() const;
  void Check() const { ThrowIfProblems(Problems()); }
};

struct LocalMappingOptions {
  int covisibility_min_weight = 15;        ///< Shared points for a covisibility edge (ORB-SLAM: 15).
  size_t triangulation_neighbours = 20;    ///< Best covisibles triangulated against (ORB-SLAM mono: 20).
  double min_baseline_depth_ratio = 0.01;  ///< Skip neighbours with baseline / median depth below this.
  double max_parallax_cos = 0.9998;        ///< Triangulate only rays with cos(parallax) below this.
  double reprojection_chi2 = 5.991;        ///< Chi-square 2 dof, 95 %, on |e|^2 / sigma^2 of the level.
  /// Times the pyramid scale factor: allowed mismatch of distance ratio and level ratio.
  double scale_consistency_factor = 1.5;
  /// Recent points found in fewer of the frames that saw them are erased.
  double culling_found_ratio = 0.25;
  int culling_min_observations = 3;  ///< ... as are those with fewer observations 2 keyframes after creation.
  size_t culling_check_age = 2;      ///< Keyframes after creation when the observation count is checked.
  size_t culling_watch_age = 3;      ///< Keyframes after creation when a point stops being a recent one.
  size_t fuse_neighbours = 20;       ///< First-order neighbours searched for duplicates.
  size_t fuse_second_neighbours = 5;    ///< Their best covisibles added to the search.
  double fuse_radius_factor = 3.0;      ///< Fuse projection radius factor.
  /// Free keyframes of local BA: the new keyframe and its best covisibles up
  /// to this many. ORB-SLAM frees every covisible; on a flight that keeps the
  /// scene in view that is the whole map, and the solve grows with it (1.2 s
  /// per keyframe after 6 s at 1080p). Keyframes beyond the cap that see the
  /// window's points enter fixed, as the window border does. 10 let the scale
  /// drift 2.6 % over the 1280x720 circle of the ORB-SLAM3 bar (ATE 0.63 m,
  /// deterministic); 30 holds all of the ~23 covisibles a keyframe has there
  /// (1.3 %, 0.35 m).
  size_t local_ba_max_keyframes = 30;
  int local_ba_iterations = 5;          ///< LM iterations of local BA.
  /// Local BA stops once an iteration lowers the cost by less than this
  /// fraction (Ceres' function_tolerance, whose default is 1e-6). On 1080p
  /// windows the first LM step takes 3-4 % off the cost, the second ~0.05 %,
  /// later ones 1e-5 or less: 1e-4 ends most solves after 3 iterations
  /// instead of 4-5 and keeps iterating where the cost still falls.
  double local_ba_function_tolerance = 1e-4;
  int local_ba_refine_iterations = 10;  ///< LM iterations after removing outliers.
  /// ... run only when more than this fraction of the observations are
  /// outliers (local BA flags ~2 of ~30 000 on the circle; the second solve
  /// cost a quarter of the stage at 1080p).
  double local_ba_refine_min_outlier_fraction = 0.01;
  double redundant_ratio = 0.9;         ///< Keyframe culled when this fraction of its points ...
  int redundant_observers = 3;          ///< ... is seen by this many other keyframes at similar scale.
  size_t queue_capacity = 8;            ///< Keyframes waiting for mapping (threaded mode).
  /// Threads of local BA (the loader sets 1 in deterministic mode: ApplyDerivedOptions).
  int ceres_threads = 1;
  /// Nice increment of the mapping thread: derived, the loader copies System.backgroundThreadNice.
  int thread_nice = 0;
  OptionProblems Problems() const;
  void Check() const { ThrowIfProblems(Problems()); }
};

/// LoopClosing.* (config/reference.yaml). Defaults follow ORB-SLAM's
/// monocular loop closing unless said otherwise.
struct LoopClosingOptions {
  bool enable = true;  ///< Detect and correct loops (needs the vocabulary).
  /// No loop is searched while the map has fewer keyframes, nor within this
  /// many keyframes after the last correction (ORB-SLAM: 10 for both).
  int min_map_keyframes = 10;
  int min_keyframes_since_loop = 10;
  /// A candidate's covisibility group must be found again by this many
  /// consecutive keyframes (ORB-SLAM counts 3 after the first: 4 in all; the
  /// flights here insert keyframes sparsely, so 3 in all by default: 2 let a
  /// threaded run of the 460 m circle accept a second, wrong loop, 35 m ATE).
  int consistent_keyframes = 3;
  /// Keyframe-to-map BoW matching: every keypoint of each window keyframe
  /// against the points of the candidate and of its best `verify_covisibles`
  /// covisibles (ORB-SLAM3 matches a candidate's covisibles too), with this
  /// ratio (ORB-SLAM: 0.75); a window keyframe needs `min_bow_matches` such
  /// 2D-3D matches before a PnP pose is tried from them (true loops on the
  /// clean circles give 50-150; on the jittered test circle the last
  /// keyframes get 9-38 against the first ones, so the bar only spares a PnP
  /// RANSAC where it cannot succeed: the guided matching below verifies).
  int verify_covisibles = 5;
  double bow_nn_ratio = 0.75;
  int min_bow_matches = 12;
  /// The first pose by EPnP in RANSAC: samples, the inlier bound (its square
  /// root is the level-0 pixel bound; chi-square 2 dof 99 %: 9.21) and the
  /// inliers to keep it as a first estimate (also the anchor's minimum).
  /// FW-ORB-SLAM's: the pose comes first because most keypoints of a loop
  /// keyframe have no point yet, so 2D-3D matches are several times more
  /// than the point-to-point ones a Sim(3) RANSAC needs. 100 samples find a
  /// 4-point all-inlier sample at 45 % inliers with 98 % probability; a
  /// failing candidate runs all of them (~0.1 ms each).
  int ransac_iterations = 100;
  double chi2_threshold = 9.21;
  int min_pnp_inliers = 8;
  /// Guided matching of the candidate's neighbourhood under that pose: radius
  /// factor (x the level's scale, level-0 px; ORB-SLAM: 10); a window keyframe
  /// keeping fewer than `min_member_inliers` inliers in its motion-only BA is
  /// not verified; the anchor and the window keyframes agreeing with it must
  /// keep `min_total_matches` inliers together (ORB-SLAM: 40 matches for one
  /// keyframe).
  double search_radius_factor = 10.0;
  int min_total_matches = 40;
  int min_member_inliers = 10;
  /// The scale (the loop's drift) is the median ratio of a point's depth in
  /// a window keyframe's camera, current map over loop side, over the
  /// verified matches whose keypoint has a point of its own, pooled over the
  /// window; at least this many. (Refining a Sim(3) on those pairs instead
  /// weighs the current side's young points as much as the old map: 0.151 vs
  /// 0.118 m ATE on the test circle, 0.12 vs 0.07 m on the 460 m circle.)
  int min_scale_pairs = 12;
  /// A matched keypoint without a point of its own pairs with the nearest one
  /// that has a point within this fraction of the image width (the ground next
  /// to it is at nearly its depth; 0: exact keypoints only). The first
  /// keyframes back over the jittered test circle's start have 0-6 exact pairs.
  double scale_pair_radius = 0.02;
  /// The window (ORB-SLAM3 v1.0 matches neighbourhoods, not single
  /// keyframes): the keyframe and its best `covisible_checks` covisibles are
  /// each verified against the candidate's neighbourhood; a window keyframe
  /// with at least `covisible_min_matches` inliers of its own must sit where
  /// the anchor (the most-verified window keyframe) puts it, within
  /// `window_max_rotation_deg` and `window_max_shift_ratio` x the median depth
  /// of its matched points (scale-free; true loops on the jittered test
  /// circle agree within 0.1-0.4 deg and 0.2-1 % of the depth), and counts as
  /// one confirmation; an agreeing weaker one (min_member_inliers) adds its
  /// inliers only, a disagreeing one is ignored.
  int covisible_checks = 3;
  int covisible_min_matches = 20;
  double window_max_rotation_deg = 2.0;
  double window_max_shift_ratio = 0.05;
  /// When no window keyframe has enough BoW matches for a PnP pose, the map's
  /// own pose of the keyframe is the first estimate (the loop side is in the
  /// same map, off by the drift): its first guided search reaches as far as
  /// a drift of this fraction of the path since the loop keyframe moves a
  /// point at the scene's median depth (at least search_radius_factor).
  double prior_drift_ratio = 0.02;
  /// Besides the database's candidates, the old keyframe nearest to where the
  /// map puts the keyframe is verified (same map: off by the drift alone):
  /// within nearby_distance_ratio x the keyframe's median scene depth
  /// (scale-free; 0: off) and looking within nearby_max_angle_deg of its
  /// optical axis; not connected to the keyframe's covisibles.
  double nearby_distance_ratio = 0.5;
  double nearby_max_angle_deg = 30.0;
  /// A loop verified with too few confirmations stays a hypothesis that the
  /// next keyframes verify where it predicts them, each adding one (and its
  /// agreeing window keyframes); dropped after this many consecutive failures
  /// (ORB-SLAM3: 2).
  int hypothesis_max_failures = 2;
  /// Plausibility (FW-ORB-SLAM's; rendered and real outdoor scenes repeat
  /// their textures, so a wrong place can match as well as the right one): the
  /// loop may move the keyframe's camera centre by at most this fraction of
  /// the path the keyframes travelled since the loop keyframe. Drift over a
  /// loop is a few percent of it; wrong loops seen on the 460 m circle jumped
  /// by 50-90 % (a loop 4 s back placed the keyframe where it was 4 s ago).
  double max_drift_ratio = 0.2;
  /// Fusion of the loop side's points into the corrected neighbourhood, radius factor (ORB-SLAM: 4).
  double fuse_radius_factor = 4.0;
  /// Covisibility edges of at least this weight enter the essential graph (ORB-SLAM: 100).
  int essential_min_weight = 100;
  int pose_graph_iterations = 20;  ///< LM iterations of the pose graph (ORB-SLAM: 20).
  /// Full bundle adjustment of the map after the pose graph, in the loop
  /// thread while mapping goes on (what was made meanwhile then follows it),
  /// as ORB-SLAM3 does. ~1 s of a second core per loop; threaded test circle
  /// 0.079-0.143 m with it against 0.107-0.205 m without, 460 m circle
  /// 0.037 / 0.078 / 0.097 m against 0.049-0.110 m.
  bool global_ba = true;
  int global_ba_iterations = 10;
  size_t queue_capacity = 8;  ///< Keyframes waiting for loop closing (threaded mode).
  /// Derived: LocalMapping's covisibility_min_weight (the loader copies it), so
  /// that connections refreshed after a correction match the mapper's.
  int covisibility_min_weight = 15;
  /// Nice increment of the loop thread: derived, the loader copies System.backgroundThreadNice.
  int thread_nice = 0;
  OptionProblems Problems() const;
  void Check() const { ThrowIfProblems(Problems()); }
};

/// MapMerging (ORB-SLAM3's "welding", run by the loop thread): the active map
/// meets another map of the Atlas (a flight that lost its map for a while, or
/// started away from a loaded one). Place recognition and verification are
/// LoopClosing's (its options apply: consistency, window, inliers, scale
/// pairs), without the drift bound, which has no meaning across maps.
struct MapMergingOptions {
  /// Search the other maps and merge (needs the vocabulary). ORB-SLAM3 has no
  /// switch; off, a flight that lost its map ends with one map per stretch.
  bool enable = true;
  /// The seam: the merging keyframe and the other map's matched keyframe,
  /// each with at most this many of its best covisibles (ORB-SLAM3 takes 25
  /// keyframes around each side; a flight here sees its keyframes for 1-2 s).
  int window_keyframes = 15;
  /// LM iterations of the welding BA: the active map's seam keyframes and
  /// the points they see free, the other map's keyframes fixed.
  int weld_ba_iterations = 10;
  OptionProblems Problems() const;
  void Check() const { ThrowIfProblems(Problems()); }
};

/// Everything a System needs, built by the settings loader from the YAML file.
struct SystemSettings {
  std::shared_ptr<const CameraModel> camera;  ///< The lens at working resolution.
  double fps = 30.0;                          ///< Frame rate, Hz.
  ORBextractorConfig orb;
  PreprocessorConfig preprocess;
  SystemConfig system;
  TrackingOptions tracking;
  LocalMappingOptions mapping;
  LoopClosingOptions loop_closing;
  MapMergingOptions merging;
  /// ORBmatcher.*: the descriptor matcher's thresholds (every thread's ORBmatcher).
  ORBmatcherOptions matcher;
  void Check() const;
};

}  // namespace fwslam
