#include "fwslam/config/slam_settings.h"

#include "fwslam/config/section_reader.h"

namespace fwslam {

void ReadSystemConfig(SettingsReader& reader, SystemConfig* o) {
  SectionReader(reader, o)
      .Read("System.deterministic", &o->deterministic)
      .Read("System.seed", &o->seed)
      .Read("System.useStabilizerRotationPrior", &o->use_stabilizer_rotation_prior)
      .Read("System.pipelinePreprocessing", &o->pipeline_preprocessing)
      .Read("System.liveCamera", &o->live_camera)
      .Read("System.backgroundThreadNice", &o->background_thread_nice)
      .Read("System.pipelineExtraction", &o->pipeline_extraction)
      .Finish();
}

void ReadTrackingOptions(SettingsReader& reader, TrackingOptions* o) {
  SectionReader(reader, o)
      .Read("Tracking.initMinFeatures", &o->init_min_features)
      .Read("Tracking.initMinMatches", &o->init_min_matches)
      .Read("Tracking.initMaxMatchFailures", &o->init_max_match_failures)
      .Read("Tracking.initWindowPx", &o->init_window_px)
      .Read("Tracking.initMaxFrames", &o->init_max_frames)
      .Read("Tracking.initMinMapPoints", &o->init_min_map_points)
      .Read("Tracking.initBaIterations", &o->init_ba_iterations)
      .Read("Tracking.initFundamentalFallback", &o->init_fundamental_fallback)
      .Read("Tracking.motionModelRadiusPx", &o->motion_model_radius_px)
      .Read("Tracking.motionModelMinMatches", &o->motion_model_min_matches)
      .Read("Tracking.minPoseInliers", &o->min_pose_inliers)
      .Read("Tracking.referenceRadiusFactor", &o->reference_radius_factor)
      .Read("Tracking.recoveryReferenceRadiusFactor", &o->recovery_reference_radius_factor)
      .Read("Tracking.localMapRadiusFactor", &o->local_map_radius_factor)
      .Read("Tracking.recoveredRadiusFactor", &o->recovered_radius_factor)
      .Read("Tracking.localMapMinInliers", &o->local_map_min_inliers)
      .Read("Tracking.maxLocalKeyframes", &o->max_local_keyframes)
      .Read("Tracking.localNeighboursPerKeyframe", &o->local_neighbours_per_keyframe)
      .Read("Tracking.recentlyLostSeconds", &o->recently_lost_seconds)
      .Read("Tracking.resetMaxKeyframes", &o->reset_max_keyframes)
      .Read("Tracking.maxKeyframeIntervalS", &o->max_keyframe_interval_s)
      .Read("Tracking.refRatio", &o->ref_ratio)
      .Read("Tracking.behindCameraRefRatio", &o->behind_camera_ref_ratio)
      .Read("Tracking.keyframeMinInliers", &o->keyframe_min_inliers)
      .Read("Tracking.poseSigmaRotationPriorRad", &o->pose_sigma_rotation_prior_rad)
      .Read("Tracking.bowReferenceNnRatio", &o->bow_reference_nn_ratio)
      .Read("Tracking.bowReferenceMinMatches", &o->bow_reference_min_matches)
      .Read("Tracking.relocNnRatio", &o->reloc_nn_ratio)
      .Read("Tracking.relocMinBowMatches", &o->reloc_min_bow_matches)
      .Read("Tracking.relocMaxCandidates", &o->reloc_max_candidates)
      .Read("Tracking.relocPnpIterations", &o->reloc_pnp_iterations)
      .Read("Tracking.relocPnpConfidence", &o->reloc_pnp_confidence)
      .Read("Tracking.relocPnpReprojectionPx", &o->reloc_pnp_reprojection_px)
      .Read("Tracking.relocPnpMinInliers", &o->reloc_pnp_min_inliers)
      .Read("Tracking.relocMinOptimizedInliers", &o->reloc_min_optimized_inliers)
      .Read("Tracking.relocMinInliers", &o->reloc_min_inliers)
      .Read("Tracking.relocSearchRadiusFactor", &o->reloc_search_radius_factor)
      .Read("Tracking.relocRefineRadiusFactor", &o->reloc_refine_radius_factor)
      .Read("Tracking.relocRefineMinInliers", &o->reloc_refine_min_inliers)
      .Finish();
}

void ReadLocalMappingOptions(SettingsReader& reader, LocalMappingOptions* o) {
  SectionReader(reader, o)
      .Read("LocalMapping.covisibilityMinWeight", &o->covisibility_min_weight)
      .Read("LocalMapping.triangulationNeighbours", &o->triangulation_neighbours)
      .Read("LocalMapping.minBaselineDepthRatio", &o->min_baseline_depth_ratio)
      .Read("LocalMapping.maxParallaxCos", &o->max_parallax_cos)
      .Read("LocalMapping.reprojectionChi2", &o->reprojection_chi2)
      .Read("LocalMapping.scaleConsistencyFactor", &o->scale_consistency_factor)
      .Read("LocalMapping.cullingFoundRatio", &o->culling_found_ratio)
      .Read("LocalMapping.cullingMinObservations", &o->culling_min_observations)
      .Read("LocalMapping.cullingCheckAge", &o->culling_check_age)
      .Read("LocalMapping.cullingWatchAge", &o->culling_watch_age)
      .Read("LocalMapping.fuseNeighbours", &o->fuse_neighbours)
      .Read("LocalMapping.fuseSecondNeighbours", &o->fuse_second_neighbours)
      .Read("LocalMapping.fuseRadiusFactor", &o->fuse_radius_factor)
      .Read("LocalMapping.localBaMaxKeyframes", &o->local_ba_max_keyframes)
      .Read("LocalMapping.localBaIterations", &o->local_ba_iterations)
      .Read("LocalMapping.localBaFunctionTolerance", &o->local_ba_function_tolerance)
      .Read("LocalMapping.localBaRefineIterations", &o->local_ba_refine_iterations)
      .Read("LocalMapping.localBaRefineMinOutlierFraction", &o->local_ba_refine_min_outlier_fraction)
      .Read("LocalMapping.redundantRatio", &o->redundant_ratio)
      .Read("LocalMapping.redundantObservers", &o->redundant_observers)
      .Read("LocalMapping.queueCapacity", &o->queue_capacity)
      .Read("LocalMapping.ceresThreads", &o->ceres_threads)
      .Finish();
}

void ReadLoopClosingOptions(SettingsReader& reader, LoopClosingOptions* o) {
  SectionReader(reader, o)
      .Read("LoopClosing.enable", &o->enable)
      .Read("LoopClosing.minMapKeyFrames", &o->min_map_keyframes)
      .Read("LoopClosing.minKeyFramesSinceLoop", &o->min_keyframes_since_loop)
      .Read("LoopClosing.consistentKeyFrames", &o->consistent_keyframes)
      .Read("LoopClosing.bowNNRatio", &o->bow_nn_ratio)
      .Read("LoopClosing.minBowMatches", &o->min_bow_matches)
      .Read("LoopClosing.verifyCovisibles", &o->verify_covisibles)
      .Read("LoopClosing.ransacIterations", &o->ransac_iterations)
      .Read("LoopClosing.chi2Threshold", &o->chi2_threshold)
      .Read("LoopClosing.minPnPInliers", &o->min_pnp_inliers)
      .Read("LoopClosing.minScalePairs", &o->min_scale_pairs)
      .Read("LoopClosing.searchRadiusFactor", &o->search_radius_factor)
      .Read("LoopClosing.minTotalMatches", &o->min_total_matches)
      .Read("LoopClosing.covisibleChecks", &o->covisible_checks)
      .Read("LoopClosing.covisibleMinMatches", &o->covisible_min_matches)
      .Read("LoopClosing.maxDriftRatio", &o->max_drift_ratio)
      .Read("LoopClosing.fuseRadiusFactor", &o->fuse_radius_factor)
      .Read("LoopClosing.essentialMinWeight", &o->essential_min_weight)
      .Read("LoopClosing.poseGraphIterations", &o->pose_graph_iterations)
      .Read("LoopClosing.globalBA", &o->global_ba)
      .Read("LoopClosing.globalBAIterations", &o->global_ba_iterations)
      .Read("LoopClosing.queueCapacity", &o->queue_capacity)
      .Finish();
}

void ReadORBmatcherOptions(SettingsReader& reader, ORBmatcherOptions* o) {
  SectionReader(reader, o)
      .Read("ORBmatcher.highThreshold", &o->high_threshold)
      .Read("ORBmatcher.lowThreshold", &o->low_threshold)
      .Read("ORBmatcher.nnRatio", &o->nn_ratio)
      .Read("ORBmatcher.pairNnRatio", &o->pair_nn_ratio)
      .Read("ORBmatcher.checkOrientation", &o->check_orientation)
      .Read("ORBmatcher.rotationSecondaryRatio", &o->rotation_secondary_ratio)
      .Read("ORBmatcher.maxViewingAngleDeg", &o->max_viewing_angle_deg)
      .Read("ORBmatcher.minDistanceMargin", &o->min_distance_margin)
      .Read("ORBmatcher.maxDistanceMargin", &o->max_distance_margin)
      .Read("ORBmatcher.frontalViewCos", &o->frontal_view_cos)
      .Read("ORBmatcher.frontalRadiusPx", &o->frontal_radius_px)
      .Read("ORBmatcher.obliqueRadiusPx", &o->oblique_radius_px)
      .Read("ORBmatcher.fuseChi2", &o->fuse_chi2)
      .Read("ORBmatcher.epipolarChi2", &o->epipolar_chi2)
      .Read("ORBmatcher.epipoleMinDistancePx", &o->epipole_min_distance_px)
      .Read("ORBmatcher.triangulationKeypointsPerCell", &o->triangulation_keypoints_per_cell)
      .Finish();
}

}  // namespace fwslam
