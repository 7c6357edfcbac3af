#include "fwslam/slam/slam_options.h"

#include <string>

#include "fwslam/core/error.h"
#include "fwslam/core/option_problems.h"

namespace fwslam {
namespace {

// Linux nice values go up to 19.
constexpr int kMaxThreadNice = 19;
// Counts in the LoopClosing section: bounds that only reject nonsense.
constexpr int kMaxCount = 100000;

}  // namespace

OptionProblems TrackingOptions::Problems() const {
  OptionChecker c;
  c.RequirePositive(init_min_features, "Tracking.initMinFeatures");
  c.RequirePositive(init_min_matches, "Tracking.initMinMatches");
  c.RequireAtLeast(init_max_match_failures, 0, "Tracking.initMaxMatchFailures");
  c.RequirePositive(init_window_px, "Tracking.initWindowPx");
  c.RequirePositive(init_max_frames, "Tracking.initMaxFrames");
  c.RequirePositive(init_min_map_points, "Tracking.initMinMapPoints");
  c.RequirePositive(init_ba_iterations, "Tracking.initBaIterations");
  c.RequirePositive(motion_model_radius_px, "Tracking.motionModelRadiusPx");
  c.RequireAtLeast(motion_model_min_matches, 0, "Tracking.motionModelMinMatches");
  c.RequirePositive(min_pose_inliers, "Tracking.minPoseInliers");
  c.RequirePositive(reference_radius_factor, "Tracking.referenceRadiusFactor");
  c.RequirePositive(recovery_reference_radius_factor, "Tracking.recoveryReferenceRadiusFactor");
  c.RequirePositive(local_map_radius_factor, "Tracking.localMapRadiusFactor");
  c.RequirePositive(recovered_radius_factor, "Tracking.recoveredRadiusFactor");
  c.RequirePositive(local_map_min_inliers, "Tracking.localMapMinInliers");
  c.RequirePositive(static_cast<double>(max_local_keyframes), "Tracking.maxLocalKeyframes");
  c.RequireAtLeast(recently_lost_seconds, 0, "Tracking.recentlyLostSeconds");
  c.RequireAtLeast(reset_max_keyframes, 0, "Tracking.resetMaxKeyframes");
  c.RequirePositive(max_keyframe_interval_s, "Tracking.maxKeyframeIntervalS");
  c.RequireRatio(ref_ratio, "Tracking.refRatio");
  c.RequireRatio(behind_camera_ref_ratio, "Tracking.behindCameraRefRatio");
  c.RequireAtLeast(keyframe_min_inliers, 0, "Tracking.keyframeMinInliers");
  c.RequirePositive(pose_sigma_rotation_prior_rad, "Tracking.poseSigmaRotationPriorRad");
  c.RequirePositive(scale_check_window_s, "Tracking.scaleCheckWindowS");
  c.Require(scale_check_max_change > 0 && scale_check_max_change < 1, "Tracking.scaleCheckMaxChange",
            "must be in (0, 1)");
  c.RequireAtLeast(scale_check_reset_within_s, 0, "Tracking.scaleCheckResetWithinS");
  c.RequireRatio(bow_reference_nn_ratio, "Tracking.bowReferenceNnRatio");
  c.RequirePositive(bow_reference_min_matches, "Tracking.bowReferenceMinMatches");
  c.RequireRatio(reloc_nn_ratio, "Tracking.relocNnRatio");
  c.Require(reloc_min_bow_matches >= 4, "Tracking.relocMinBowMatches", "must be >= 4 (PnP)");
  c.RequirePositive(reloc_max_candidates, "Tracking.relocMaxCandidates");
  c.RequirePositive(reloc_pnp_iterations, "Tracking.relocPnpIterations");
  c.Require(reloc_pnp_confidence > 0 && reloc_pnp_confidence < 1, "Tracking.relocPnpConfidence",
            "must be in (0, 1)");
  c.RequirePositive(reloc_pnp_reprojection_px, "Tracking.relocPnpReprojectionPx");
  c.RequireAtLeast(reloc_pnp_min_inliers, 4, "Tracking.relocPnpMinInliers");
  c.Require(reloc_min_optimized_inliers > 0 && reloc_min_optimized_inliers <= reloc_min_inliers,
            "Tracking.relocMinOptimizedInliers", "must be in (0, Tracking.relocMinInliers]");
  c.Require(reloc_refine_min_inliers <= reloc_min_inliers, "Tracking.relocRefineMinInliers",
            "must be <= Tracking.relocMinInliers");
  c.RequirePositive(reloc_search_radius_factor, "Tracking.relocSearchRadiusFactor");
  c.RequirePositive(reloc_refine_radius_factor, "Tracking.relocRefineRadiusFactor");
  return c.Problems();
}

OptionProblems LocalMappingOptions::Problems() const {
  OptionChecker c;
  c.RequirePositive(covisibility_min_weight, "LocalMapping.covisibilityMinWeight");
  c.RequirePositive(static_cast<double>(triangulation_neighbours), "LocalMapping.triangulationNeighbours");
  c.RequireAtLeast(min_baseline_depth_ratio, 0, "LocalMapping.minBaselineDepthRatio");
  c.Require(max_parallax_cos > 0 && max_parallax_cos < 1, "LocalMapping.maxParallaxCos", "must be in (0, 1)");
  c.RequirePositive(reprojection_chi2, "LocalMapping.reprojectionChi2");
  c.RequireAtLeast(scale_consistency_factor, 1, "LocalMapping.scaleConsistencyFactor");
  c.RequireIn(culling_found_ratio, 0, 1, "LocalMapping.cullingFoundRatio");
  c.RequireAtLeast(culling_min_observations, 0, "LocalMapping.cullingMinObservations");
  c.Require(culling_check_age < culling_watch_age, "LocalMapping.cullingCheckAge",
            "must be < LocalMapping.cullingWatchAge");
  c.RequirePositive(fuse_radius_factor, "LocalMapping.fuseRadiusFactor");
  c.RequirePositive(static_cast<double>(local_ba_max_keyframes), "LocalMapping.localBaMaxKeyframes");
  c.RequirePositive(local_ba_iterations, "LocalMapping.localBaIterations");
  c.RequireAtLeast(local_ba_function_tolerance, 0, "LocalMapping.localBaFunctionTolerance");
  c.RequireAtLeast(local_ba_refine_iterations, 0, "LocalMapping.localBaRefineIterations");
  c.Require(local_ba_refine_min_outlier_fraction >= 0 && local_ba_refine_min_outlier_fraction < 1,
            "LocalMapping.localBaRefineMinOutlierFraction", "must be in [0, 1)");
  c.RequireRatio(redundant_ratio, "LocalMapping.redundantRatio");
  c.RequirePositive(redundant_observers, "LocalMapping.redundantObservers");
  c.RequirePositive(static_cast<double>(queue_capacity), "LocalMapping.queueCapacity");
  c.RequirePositive(ceres_threads, "LocalMapping.ceresThreads");
  c.RequireIn(thread_nice, 0, kMaxThreadNice, "System.backgroundThreadNice");
  return c.Problems();
}

OptionProblems LoopClosingOptions::Problems() const {
  OptionChecker c;
  c.RequireIn(min_map_keyframes, 3, kMaxCount, "LoopClosing.minMapKeyFrames");
  c.RequireIn(min_keyframes_since_loop, 0, kMaxCount, "LoopClosing.minKeyFramesSinceLoop");
  c.RequireIn(consistent_keyframes, 1, 100, "LoopClosing.consistentKeyFrames");
  c.RequireIn(verify_covisibles, 0, 1000, "LoopClosing.verifyCovisibles");
  c.RequireRatio(bow_nn_ratio, "LoopClosing.bowNNRatio");
  c.RequireIn(min_bow_matches, 3, kMaxCount, "LoopClosing.minBowMatches");
  c.RequireIn(ransac_iterations, 1, kMaxCount, "LoopClosing.ransacIterations");
  c.RequireIn(chi2_threshold, 1e-6, 1e6, "LoopClosing.chi2Threshold");
  c.RequireIn(min_pnp_inliers, 4, kMaxCount, "LoopClosing.minPnPInliers");
  c.Require(min_pnp_inliers <= min_bow_matches, "LoopClosing.minPnPInliers",
            "must be <= LoopClosing.minBowMatches (" + std::to_string(min_bow_matches) + ")");
  c.RequireIn(min_scale_pairs, 1, kMaxCount, "LoopClosing.minScalePairs");
  c.RequireIn(scale_pair_radius, 0.0, 0.5, "LoopClosing.scalePairRadius");
  c.RequireIn(search_radius_factor, 1e-3, 1e3, "LoopClosing.searchRadiusFactor");
  c.RequireIn(min_total_matches, 3, kMaxCount, "LoopClosing.minTotalMatches");
  c.Require(min_total_matches >= min_pnp_inliers, "LoopClosing.minTotalMatches",
            "must be >= LoopClosing.minPnPInliers (" + std::to_string(min_pnp_inliers) + ")");
  c.RequireIn(covisible_checks, 0, 1000, "LoopClosing.covisibleChecks");
  c.RequireIn(covisible_min_matches, 1, kMaxCount, "LoopClosing.covisibleMinMatches");
  c.RequireIn(window_max_rotation_deg, 0.0, 180.0, "LoopClosing.windowMaxRotationDeg");
  c.RequireIn(window_max_shift_ratio, 0.0, 1e6, "LoopClosing.windowMaxShiftRatio");
  c.RequireIn(prior_drift_ratio, 0.0, 1.0, "LoopClosing.priorDriftRatio");
  c.RequireIn(hypothesis_max_failures, 1, 1000, "LoopClosing.hypothesisMaxFailures");
  c.RequireIn(min_member_inliers, 1, kMaxCount, "LoopClosing.minMemberInliers");
  c.RequireIn(nearby_distance_ratio, 0.0, 1e6, "LoopClosing.nearbyDistanceRatio");
  c.RequireIn(nearby_max_angle_deg, 0.0, 180.0, "LoopClosing.nearbyMaxAngleDeg");
  c.RequireIn(max_drift_ratio, 1e-6, 1e6, "LoopClosing.maxDriftRatio");
  c.RequireIn(fuse_radius_factor, 1e-3, 1e3, "LoopClosing.fuseRadiusFactor");
  c.RequireIn(essential_min_weight, 1, kMaxCount, "LoopClosing.essentialMinWeight");
  c.RequireIn(pose_graph_iterations, 1, 1000, "LoopClosing.poseGraphIterations");
  c.RequireIn(global_ba_iterations, 1, 1000, "LoopClosing.globalBAIterations");
  c.RequirePositive(static_cast<double>(queue_capacity), "LoopClosing.queueCapacity");
  c.RequirePositive(covisibility_min_weight, "LocalMapping.covisibilityMinWeight");
  c.RequireIn(thread_nice, 0, kMaxThreadNice, "System.backgroundThreadNice");
  return c.Problems();
}

OptionProblems MapMergingOptions::Problems() const {
  OptionChecker c;
  c.RequireIn(window_keyframes, 1, 1000, "MapMerging.windowKeyFrames");
  c.RequireIn(weld_ba_iterations, 1, 1000, "MapMerging.weldBAIterations");
  return c.Problems();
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
  merging.Check();
  matcher.Check();
}

}  // namespace fwslam
