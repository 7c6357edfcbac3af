#include "fwslam/config/slam_settings.h"

#include <string>
#include <utility>
#include <vector>

#include "fwslam/config/section_reader.h"

namespace fwslam {
namespace {

// The key of every field of a section, in the struct's order: the one table
// both the reader and the log line use.
template <typename Visit>
void MapMergingKeys(MapMergingOptions* o, Visit&& visit) {
  visit("MapMerging.enable", &o->enable);
  visit("MapMerging.windowKeyFrames", &o->window_keyframes);
  visit("MapMerging.weldBAIterations", &o->weld_ba_iterations);
}

template <typename Visit>
void TrackingKeys(TrackingOptions* o, Visit&& visit) {
  visit("Tracking.initMinFeatures", &o->init_min_features);
  visit("Tracking.initMinMatches", &o->init_min_matches);
  visit("Tracking.initMaxMatchFailures", &o->init_max_match_failures);
  visit("Tracking.initWindowPx", &o->init_window_px);
  visit("Tracking.initMaxFrames", &o->init_max_frames);
  visit("Tracking.initMinMapPoints", &o->init_min_map_points);
  visit("Tracking.initBaIterations", &o->init_ba_iterations);
  visit("Tracking.initFundamentalFallback", &o->init_fundamental_fallback);
  visit("Tracking.motionModelRadiusPx", &o->motion_model_radius_px);
  visit("Tracking.motionModelMinMatches", &o->motion_model_min_matches);
  visit("Tracking.minPoseInliers", &o->min_pose_inliers);
  visit("Tracking.referenceRadiusFactor", &o->reference_radius_factor);
  visit("Tracking.recoveryReferenceRadiusFactor", &o->recovery_reference_radius_factor);
  visit("Tracking.localMapRadiusFactor", &o->local_map_radius_factor);
  visit("Tracking.recoveredRadiusFactor", &o->recovered_radius_factor);
  visit("Tracking.localMapMinInliers", &o->local_map_min_inliers);
  visit("Tracking.maxLocalKeyframes", &o->max_local_keyframes);
  visit("Tracking.localNeighboursPerKeyframe", &o->local_neighbours_per_keyframe);
  visit("Tracking.recentlyLostSeconds", &o->recently_lost_seconds);
  visit("Tracking.resetMaxKeyframes", &o->reset_max_keyframes);
  visit("Tracking.maxKeyframeIntervalS", &o->max_keyframe_interval_s);
  visit("Tracking.refRatio", &o->ref_ratio);
  visit("Tracking.behindCameraRefRatio", &o->behind_camera_ref_ratio);
  visit("Tracking.keyframeMinInliers", &o->keyframe_min_inliers);
  visit("Tracking.poseSigmaRotationPriorRad", &o->pose_sigma_rotation_prior_rad);
  visit("Tracking.scaleCheckWindowS", &o->scale_check_window_s);
  visit("Tracking.scaleCheckMaxChange", &o->scale_check_max_change);
  visit("Tracking.scaleCheckResetWithinS", &o->scale_check_reset_within_s);
  visit("Tracking.bowReferenceNnRatio", &o->bow_reference_nn_ratio);
  visit("Tracking.bowReferenceMinMatches", &o->bow_reference_min_matches);
  visit("Tracking.relocNnRatio", &o->reloc_nn_ratio);
  visit("Tracking.relocMinBowMatches", &o->reloc_min_bow_matches);
  visit("Tracking.relocMaxCandidates", &o->reloc_max_candidates);
  visit("Tracking.relocPnpIterations", &o->reloc_pnp_iterations);
  visit("Tracking.relocPnpConfidence", &o->reloc_pnp_confidence);
  visit("Tracking.relocPnpReprojectionPx", &o->reloc_pnp_reprojection_px);
  visit("Tracking.relocPnpMinInliers", &o->reloc_pnp_min_inliers);
  visit("Tracking.relocMinOptimizedInliers", &o->reloc_min_optimized_inliers);
  visit("Tracking.relocMinInliers", &o->reloc_min_inliers);
  visit("Tracking.relocSearchRadiusFactor", &o->reloc_search_radius_factor);
  visit("Tracking.relocRefineRadiusFactor", &o->reloc_refine_radius_factor);
  visit("Tracking.relocRefineMinInliers", &o->reloc_refine_min_inliers);
}

template <typename Visit>
void LocalMappingKeys(LocalMappingOptions* o, Visit&& visit) {
  visit("LocalMapping.covisibilityMinWeight", &o->covisibility_min_weight);
  visit("LocalMapping.triangulationNeighbours", &o->triangulation_neighbours);
  visit("LocalMapping.minBaselineDepthRatio", &o->min_baseline_depth_ratio);
  visit("LocalMapping.maxParallaxCos", &o->max_parallax_cos);
  visit("LocalMapping.reprojectionChi2", &o->reprojection_chi2);
  visit("LocalMapping.scaleConsistencyFactor", &o->scale_consistency_factor);
  visit("LocalMapping.cullingFoundRatio", &o->culling_found_ratio);
  visit("LocalMapping.cullingMinObservations", &o->culling_min_observations);
  visit("LocalMapping.cullingCheckAge", &o->culling_check_age);
  visit("LocalMapping.cullingWatchAge", &o->culling_watch_age);
  visit("LocalMapping.fuseNeighbours", &o->fuse_neighbours);
  visit("LocalMapping.fuseSecondNeighbours", &o->fuse_second_neighbours);
  visit("LocalMapping.fuseRadiusFactor", &o->fuse_radius_factor);
  visit("LocalMapping.localBaMaxKeyframes", &o->local_ba_max_keyframes);
  visit("LocalMapping.localBaIterations", &o->local_ba_iterations);
  visit("LocalMapping.localBaFunctionTolerance", &o->local_ba_function_tolerance);
  visit("LocalMapping.localBaRefineIterations", &o->local_ba_refine_iterations);
  visit("LocalMapping.localBaRefineMinOutlierFraction", &o->local_ba_refine_min_outlier_fraction);
  visit("LocalMapping.redundantRatio", &o->redundant_ratio);
  visit("LocalMapping.redundantObservers", &o->redundant_observers);
  visit("LocalMapping.queueCapacity", &o->queue_capacity);
  visit("LocalMapping.ceresThreads", &o->ceres_threads);
}

template <typename Visit>
void ORBmatcherKeys(ORBmatcherOptions* o, Visit&& visit) {
  visit("ORBmatcher.highThreshold", &o->high_threshold);
  visit("ORBmatcher.lowThreshold", &o->low_threshold);
  visit("ORBmatcher.nnRatio", &o->nn_ratio);
  visit("ORBmatcher.pairNnRatio", &o->pair_nn_ratio);
  visit("ORBmatcher.checkOrientation", &o->check_orientation);
  visit("ORBmatcher.rotationSecondaryRatio", &o->rotation_secondary_ratio);
  visit("ORBmatcher.maxViewingAngleDeg", &o->max_viewing_angle_deg);
  visit("ORBmatcher.minDistanceMargin", &o->min_distance_margin);
  visit("ORBmatcher.maxDistanceMargin", &o->max_distance_margin);
  visit("ORBmatcher.frontalViewCos", &o->frontal_view_cos);
  visit("ORBmatcher.frontalRadiusPx", &o->frontal_radius_px);
  visit("ORBmatcher.obliqueRadiusPx", &o->oblique_radius_px);
  visit("ORBmatcher.fuseChi2", &o->fuse_chi2);
  visit("ORBmatcher.epipolarChi2", &o->epipolar_chi2);
  visit("ORBmatcher.epipoleMinDistancePx", &o->epipole_min_distance_px);
  visit("ORBmatcher.triangulationKeypointsPerCell", &o->triangulation_keypoints_per_cell);
}

// "  <Section>: key=value ..." for the fields that differ from the defaults.
template <typename Options, typename Keys>
std::string DescribeChanged(const std::string& section, const Options& effective, Keys keys) {
  Options current = effective;
  Options defaults;
  std::vector<std::pair<std::string, std::string>> values, default_values;
  keys(&current, [&](const char* key, auto* field) { values.emplace_back(key, OptionText(*field)); });
  keys(&defaults, [&](const char* key, auto* field) { default_values.emplace_back(key, OptionText(*field)); });
  std::string line = "  " + section + ":";
  bool changed = false;
  for (size_t i = 0; i < values.size(); ++i) {
    if (values[i].second == default_values[i].second) continue;
    line += " " + values[i].first.substr(section.size() + 1) + "=" + values[i].second;
    changed = true;
  }
  return line + (changed ? "" : " defaults") + "\n";
}

}  // namespace

void ReadSystemConfig(SettingsReader& reader, SystemConfig* o) {
  SectionReader(reader, o)
      .Read("System.deterministic", &o->deterministic)
      .Read("System.seed", &o->seed)
      .Read("System.useStabilizerRotationPrior", &o->use_stabilizer_rotation_prior)
      .Read("System.pipelinePreprocessing", &o->pipeline_preprocessing)
      .Read("System.liveCamera", &o->live_camera)
      .Read("System.backgroundThreadNice", &o->background_thread_nice)
      .Read("System.pipelineExtraction", &o->pipeline_extraction)
      .Read("System.localizationOnly", &o->localization_only)
      .Read("System.LoadAtlasFromFile", &o->load_atlas_from_file)
      .Read("System.SaveAtlasToFile", &o->save_atlas_to_file)
      .Finish();
}

void ReadTrackingOptions(SettingsReader& reader, TrackingOptions* o) {
  SectionReader<TrackingOptions> section(reader, o);
  TrackingKeys(o, [&section](const char* key, auto* field) { section.Read(key, field); });
  section.Finish();
}

void ReadLocalMappingOptions(SettingsReader& reader, LocalMappingOptions* o) {
  SectionReader<LocalMappingOptions> section(reader, o);
  LocalMappingKeys(o, [&section](const char* key, auto* field) { section.Read(key, field); });
  section.Finish();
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
      .Read("LoopClosing.scalePairRadius", &o->scale_pair_radius)
      .Read("LoopClosing.searchRadiusFactor", &o->search_radius_factor)
      .Read("LoopClosing.minTotalMatches", &o->min_total_matches)
      .Read("LoopClosing.covisibleChecks", &o->covisible_checks)
      .Read("LoopClosing.covisibleMinMatches", &o->covisible_min_matches)
      .Read("LoopClosing.windowMaxRotationDeg", &o->window_max_rotation_deg)
      .Read("LoopClosing.windowMaxShiftRatio", &o->window_max_shift_ratio)
      .Read("LoopClosing.priorDriftRatio", &o->prior_drift_ratio)
      .Read("LoopClosing.hypothesisMaxFailures", &o->hypothesis_max_failures)
      .Read("LoopClosing.minMemberInliers", &o->min_member_inliers)
      .Read("LoopClosing.nearbyDistanceRatio", &o->nearby_distance_ratio)
      .Read("LoopClosing.nearbyMaxAngleDeg", &o->nearby_max_angle_deg)
      .Read("LoopClosing.maxDriftRatio", &o->max_drift_ratio)
      .Read("LoopClosing.fuseRadiusFactor", &o->fuse_radius_factor)
      .Read("LoopClosing.essentialMinWeight", &o->essential_min_weight)
      .Read("LoopClosing.poseGraphIterations", &o->pose_graph_iterations)
      .Read("LoopClosing.globalBA", &o->global_ba)
      .Read("LoopClosing.globalBAIterations", &o->global_ba_iterations)
      .Read("LoopClosing.queueCapacity", &o->queue_capacity)
      .Finish();
}

void ReadMapMergingOptions(SettingsReader& reader, MapMergingOptions* o) {
  SectionReader<MapMergingOptions> section(reader, o);
  MapMergingKeys(o, [&section](const char* key, auto* field) { section.Read(key, field); });
  section.Finish();
}

void ReadORBmatcherOptions(SettingsReader& reader, ORBmatcherOptions* o) {
  SectionReader<ORBmatcherOptions> section(reader, o);
  ORBmatcherKeys(o, [&section](const char* key, auto* field) { section.Read(key, field); });
  section.Finish();
}

std::string DescribeTrackingOptions(const TrackingOptions& options) {
  return DescribeChanged("Tracking", options, [](TrackingOptions* o, auto&& visit) { TrackingKeys(o, visit); });
}

std::string DescribeLocalMappingOptions(const LocalMappingOptions& options) {
  return DescribeChanged("LocalMapping", options,
                         [](LocalMappingOptions* o, auto&& visit) { LocalMappingKeys(o, visit); });
}

std::string DescribeMapMergingOptions(const MapMergingOptions& options) {
  return DescribeChanged("MapMerging", options, [](MapMergingOptions* o, auto&& visit) { MapMergingKeys(o, visit); });
}

std::string DescribeORBmatcherOptions(const ORBmatcherOptions& options) {
  return DescribeChanged("ORBmatcher", options, [](ORBmatcherOptions* o, auto&& visit) { ORBmatcherKeys(o, visit); });
}

}  // namespace fwslam
