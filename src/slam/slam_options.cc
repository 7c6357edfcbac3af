#include "fwslam/slam/slam_options.h"

#include <string>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {

void Require(bool condition, const char* what) {
  if (!condition) throw Error(std::string(what));
}

// Linux nice values go up to 19.
constexpr int kMaxThreadNice = 19;

}  // namespace

void TrackingOptions::Check() const {
  Require(init_min_features > 0, "TrackingOptions: init_min_features must be > 0");
  Require(init_min_matches > 0, "TrackingOptions: init_min_matches must be > 0");
  Require(init_window_px > 0, "TrackingOptions: init_window_px must be > 0");
  Require(init_max_frames > 0, "TrackingOptions: init_max_frames must be > 0");
  Require(init_min_map_points > 0, "TrackingOptions: init_min_map_points must be > 0");
  Require(init_ba_iterations > 0, "TrackingOptions: init_ba_iterations must be > 0");
  Require(motion_model_radius_px > 0, "TrackingOptions: motion_model_radius_px must be > 0");
  Require(min_pose_inliers > 0, "TrackingOptions: min_pose_inliers must be > 0");
  Require(reference_radius_factor > 0 && recovery_reference_radius_factor > 0 &&
              local_map_radius_factor > 0 && recovered_radius_factor > 0,
          "TrackingOptions: search radius factors must be > 0");
  Require(local_map_min_inliers > 0, "TrackingOptions: local_map_min_inliers must be > 0");
  Require(max_local_keyframes > 0, "TrackingOptions: max_local_keyframes must be > 0");
  Require(recently_lost_seconds >= 0, "TrackingOptions: recently_lost_seconds must be >= 0");
  Require(max_keyframe_interval_s > 0, "TrackingOptions: max_keyframe_interval_s must be > 0");
  Require(ref_ratio > 0 && ref_ratio <= 1, "TrackingOptions: ref_ratio must be in (0, 1]");
  Require(pose_sigma_rotation_prior_rad > 0, "TrackingOptions: pose_sigma_rotation_prior_rad must be > 0");
  Require(bow_reference_nn_ratio > 0 && bow_reference_nn_ratio <= 1 && reloc_nn_ratio > 0 && reloc_nn_ratio <= 1,
          "TrackingOptions: bow_reference_nn_ratio and reloc_nn_ratio must be in (0, 1]");
  Require(bow_reference_min_matches > 0, "TrackingOptions: bow_reference_min_matches must be > 0");
  Require(reloc_min_bow_matches >= 4, "TrackingOptions: reloc_min_bow_matches must be >= 4 (PnP)");
  Require(reloc_max_candidates > 0, "TrackingOptions: reloc_max_candidates must be > 0");
  Require(reloc_pnp_iterations > 0, "TrackingOptions: reloc_pnp_iterations must be > 0");
  Require(reloc_pnp_confidence > 0 && reloc_pnp_confidence < 1,
          "TrackingOptions: reloc_pnp_confidence must be in (0, 1)");
  Require(reloc_pnp_reprojection_px > 0, "TrackingOptions: reloc_pnp_reprojection_px must be > 0");
  Require(reloc_pnp_min_inliers >= 4, "TrackingOptions: reloc_pnp_min_inliers must be >= 4");
  Require(reloc_min_optimized_inliers > 0 && reloc_min_optimized_inliers <= reloc_min_inliers,
          "TrackingOptions: reloc_min_optimized_inliers must be in (0, reloc_min_inliers]");
  Require(reloc_refine_min_inliers <= reloc_min_inliers,
          "TrackingOptions: reloc_refine_min_inliers must be <= reloc_min_inliers");
  Require(reloc_search_radius_factor > 0 && reloc_refine_radius_factor > 0,
          "TrackingOptions: reloc search radius factors must be > 0");
}

void LocalMappingOptions::Check() const {
  Require(covisibility_min_weight > 0, "LocalMappingOptions: covisibility_min_weight must be > 0");
  Require(triangulation_neighbours > 0, "LocalMappingOptions: triangulation_neighbours must be > 0");
  Require(max_parallax_cos > 0 && max_parallax_cos < 1,
          "LocalMappingOptions: max_parallax_cos must be in (0, 1)");
  Require(reprojection_chi2 > 0, "LocalMappingOptions: reprojection_chi2 must be > 0");
  Require(scale_consistency_factor >= 1, "LocalMappingOptions: scale_consistency_factor must be >= 1");
  Require(culling_found_ratio >= 0 && culling_found_ratio <= 1,
          "LocalMappingOptions: culling_found_ratio must be in [0, 1]");
  Require(culling_check_age < culling_watch_age,
          "LocalMappingOptions: culling_check_age must be < culling_watch_age");
  Require(fuse_radius_factor > 0, "LocalMappingOptions: fuse_radius_factor must be > 0");
  Require(local_ba_max_keyframes > 0, "LocalMappingOptions: local_ba_max_keyframes must be > 0");
  Require(local_ba_iterations > 0, "LocalMappingOptions: local_ba_iterations must be > 0");
  Require(local_ba_function_tolerance >= 0, "LocalMappingOptions: local_ba_function_tolerance must be >= 0");
  Require(local_ba_refine_iterations >= 0, "LocalMappingOptions: local_ba_refine_iterations must be >= 0");
  Require(local_ba_refine_min_outlier_fraction >= 0 && local_ba_refine_min_outlier_fraction < 1,
          "LocalMappingOptions: local_ba_refine_min_outlier_fraction must be in [0, 1)");
  Require(redundant_ratio > 0 && redundant_ratio <= 1,
          "LocalMappingOptions: redundant_ratio must be in (0, 1]");
  Require(redundant_observers > 0, "LocalMappingOptions: redundant_observers must be > 0");
  Require(queue_capacity > 0, "LocalMappingOptions: queue_capacity must be > 0");
  Require(ceres_threads > 0, "LocalMappingOptions: ceres_threads must be > 0");
  Require(thread_nice >= 0 && thread_nice <= kMaxThreadNice, "LocalMappingOptions: thread_nice must be in [0, 19]");
}

void LoopClosingOptions::Check() const {
  Require(min_map_keyframes >= 3, "LoopClosing.min_map_keyframes must be >= 3");
  Require(min_keyframes_since_loop >= 0, "LoopClosing.min_keyframes_since_loop must be >= 0");
  Require(consistent_keyframes >= 1, "LoopClosing.consistent_keyframes must be >= 1");
  Require(verify_covisibles >= 0, "LoopClosing.verifyCovisibles must be >= 0");
  Require(bow_nn_ratio > 0 && bow_nn_ratio <= 1, "LoopClosing.bow_nn_ratio must be in (0, 1]");
  Require(min_bow_matches >= 3, "LoopClosing.min_bow_matches must be >= 3");
  Require(ransac_iterations > 0, "LoopClosing.ransac_iterations must be > 0");
  Require(chi2_threshold > 0, "LoopClosing.chi2_threshold must be > 0");
  Require(min_pnp_inliers >= 4 && min_pnp_inliers <= min_bow_matches,
          "LoopClosing.min_pnp_inliers must be in [4, LoopClosing.min_bow_matches]");
  Require(min_scale_pairs >= 1, "LoopClosing.min_scale_pairs must be >= 1");
  Require(covisible_checks >= 0, "LoopClosing.covisible_checks must be >= 0");
  Require(covisible_min_matches >= 1, "LoopClosing.covisible_min_matches must be >= 1");
  Require(max_drift_ratio > 0, "LoopClosing.max_drift_ratio must be > 0");
  Require(search_radius_factor > 0, "LoopClosing.search_radius_factor must be > 0");
  Require(min_total_matches >= min_pnp_inliers,
          "LoopClosing.min_total_matches must be >= LoopClosing.min_pnp_inliers");
  Require(fuse_radius_factor > 0, "LoopClosing.fuse_radius_factor must be > 0");
  Require(essential_min_weight > 0, "LoopClosing.essential_min_weight must be > 0");
  Require(pose_graph_iterations > 0, "LoopClosing.pose_graph_iterations must be > 0");
  Require(global_ba_iterations > 0, "LoopClosing.global_ba_iterations must be > 0");
  Require(thread_nice >= 0 && thread_nice <= kMaxThreadNice, "LoopClosingOptions: thread_nice must be in [0, 19]");
}

void SystemSettings::Check() const {
  if (!camera) throw Error("SystemSettings: no camera model");
  if (camera->width <= 0 || camera->height <= 0) throw Error("SystemSettings: camera size must be positive");
  if (!(fps > 0)) throw Error("SystemSettings: fps must be > 0");
  orb.Check();
  preprocess.Check();
  system.Check();
  tracking.Check();
  mapping.Check();
  loop_closing.Check();
}

}  // namespace fwslam
