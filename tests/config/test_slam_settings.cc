// The SLAM sections of a settings file: Tracking.*, LocalMapping.*,
// ORBmatcher.*, MapMerging.* (a fixture of non-default values each, every field checked),
// the values ToSystemSettings derives, the one error that names every bad key,
// and config/reference.yaml as the documentation of every key at its default.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "fwslam/config/settings.h"
#include "fwslam/config/system_settings.h"
#include "fwslam/core/error.h"

#include "../testing/error_message.h"

namespace fwslam {
namespace {

const std::string kData = std::string(FWSLAM_SOURCE_DIR) + "/tests/config/data/";
const std::string kMinimalCamera =
    "%YAML:1.0\n"
    "Camera.fx: 500\nCamera.fy: 500\nCamera.cx: 320\nCamera.cy: 240\n"
    "Camera.width: 640\nCamera.height: 480\nCamera.fps: 30\n";

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(FWSLAM_TEST_DATA_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(SlamSettings, TrackingSectionEveryField) {
  const Settings s = LoadSettings(kData + "tracking.yaml");
  const TrackingOptions& o = s.tracking;
  EXPECT_EQ(o.init_min_features, 110);
  EXPECT_EQ(o.init_min_matches, 65);
  EXPECT_EQ(o.init_max_match_failures, 4);
  EXPECT_EQ(o.init_window_px, 120.5);
  EXPECT_EQ(o.init_max_frames, 35);
  EXPECT_EQ(o.init_min_map_points, 55);
  EXPECT_EQ(o.init_ba_iterations, 25);
  EXPECT_FALSE(o.init_fundamental_fallback);
  EXPECT_EQ(o.motion_model_radius_px, 17.5);
  EXPECT_EQ(o.motion_model_min_matches, 22);
  EXPECT_EQ(o.min_pose_inliers, 12);
  EXPECT_EQ(o.reference_radius_factor, 6.5);
  EXPECT_EQ(o.recovery_reference_radius_factor, 13.5);
  EXPECT_EQ(o.local_map_radius_factor, 1.25);
  EXPECT_EQ(o.recovered_radius_factor, 3.5);
  EXPECT_EQ(o.local_map_min_inliers, 33);
  EXPECT_EQ(o.max_local_keyframes, 70u);
  EXPECT_EQ(o.local_neighbours_per_keyframe, 12u);
  EXPECT_EQ(o.recently_lost_seconds, 1.5);
  EXPECT_EQ(o.reset_max_keyframes, 6);
  EXPECT_EQ(o.max_keyframe_interval_s, 0.75);
  EXPECT_EQ(o.ref_ratio, 0.85);
  EXPECT_EQ(o.behind_camera_ref_ratio, 0.65);
  EXPECT_EQ(o.keyframe_min_inliers, 16);
  EXPECT_EQ(o.pose_sigma_rotation_prior_rad, 0.02);
  EXPECT_EQ(o.scale_check_window_s, 2.5);
  EXPECT_EQ(o.scale_check_max_change, 0.3);
  EXPECT_EQ(o.scale_check_reset_within_s, 5.0);
  EXPECT_EQ(o.bow_reference_nn_ratio, 0.65);
  EXPECT_EQ(o.bow_reference_min_matches, 17);
  EXPECT_EQ(o.reloc_nn_ratio, 0.7);
  EXPECT_EQ(o.reloc_min_bow_matches, 18);
  EXPECT_EQ(o.reloc_max_candidates, 8);
  EXPECT_EQ(o.reloc_pnp_iterations, 250);
  EXPECT_EQ(o.reloc_pnp_confidence, 0.95);
  EXPECT_EQ(o.reloc_pnp_reprojection_px, 4.5);
  EXPECT_EQ(o.reloc_pnp_min_inliers, 11);
  EXPECT_EQ(o.reloc_min_optimized_inliers, 12);
  EXPECT_EQ(o.reloc_min_inliers, 45);
  EXPECT_EQ(o.reloc_search_radius_factor, 2.5);
  EXPECT_EQ(o.reloc_refine_radius_factor, 1.5);
  EXPECT_EQ(o.reloc_refine_min_inliers, 28);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

// The fixture sets cullingCheckAge 3 before cullingWatchAge 4: 3 alone breaks
// the rule against the default watch age 3, so this also shows that a
// section's rules are judged on the whole section, whatever the key order.
TEST(SlamSettings, LocalMappingSectionEveryField) {
  const Settings s = LoadSettings(kData + "local_mapping.yaml");
  const LocalMappingOptions& o = s.mapping;
  EXPECT_EQ(o.covisibility_min_weight, 17);
  EXPECT_EQ(o.triangulation_neighbours, 18u);
  EXPECT_EQ(o.min_baseline_depth_ratio, 0.02);
  EXPECT_EQ(o.max_parallax_cos, 0.9997);
  EXPECT_EQ(o.reprojection_chi2, 6.5);
  EXPECT_EQ(o.scale_consistency_factor, 1.75);
  EXPECT_EQ(o.culling_found_ratio, 0.3);
  EXPECT_EQ(o.culling_min_observations, 4);
  EXPECT_EQ(o.culling_check_age, 3u);
  EXPECT_EQ(o.culling_watch_age, 4u);
  EXPECT_EQ(o.fuse_neighbours, 15u);
  EXPECT_EQ(o.fuse_second_neighbours, 4u);
  EXPECT_EQ(o.fuse_radius_factor, 2.5);
  EXPECT_EQ(o.local_ba_max_keyframes, 25u);
  EXPECT_EQ(o.local_ba_iterations, 6);
  EXPECT_EQ(o.local_ba_function_tolerance, 0.0002);
  EXPECT_EQ(o.local_ba_refine_iterations, 8);
  EXPECT_EQ(o.local_ba_refine_min_outlier_fraction, 0.02);
  EXPECT_EQ(o.redundant_ratio, 0.85);
  EXPECT_EQ(o.redundant_observers, 4);
  EXPECT_EQ(o.queue_capacity, 9u);
  EXPECT_EQ(o.ceres_threads, 2);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

TEST(SlamSettings, ORBmatcherSectionEveryField) {
  const Settings s = LoadSettings(kData + "orb_matcher.yaml");
  const ORBmatcherOptions& o = s.matcher;
  EXPECT_EQ(o.high_threshold, 90);
  EXPECT_EQ(o.low_threshold, 45);
  EXPECT_EQ(o.nn_ratio, 0.75);
  EXPECT_EQ(o.pair_nn_ratio, 0.85);
  EXPECT_FALSE(o.check_orientation);
  EXPECT_EQ(o.rotation_secondary_ratio, 0.2f);
  EXPECT_EQ(o.max_viewing_angle_deg, 55.0);
  EXPECT_EQ(o.min_distance_margin, 0.75);
  EXPECT_EQ(o.max_distance_margin, 1.25);
  EXPECT_EQ(o.frontal_view_cos, 0.997);
  EXPECT_EQ(o.frontal_radius_px, 3.0);
  EXPECT_EQ(o.oblique_radius_px, 5.0);
  EXPECT_EQ(o.fuse_chi2, 6.5);
  EXPECT_EQ(o.epipolar_chi2, 4.5);
  EXPECT_EQ(o.epipole_min_distance_px, 12.0);
  EXPECT_EQ(o.triangulation_keypoints_per_cell, 3.0);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

TEST(SlamSettings, MapMergingSectionEveryField) {
  const Settings s = LoadSettings(kData + "map_merging.yaml");
  const MapMergingOptions& o = s.merging;
  EXPECT_FALSE(o.enable);
  EXPECT_EQ(o.window_keyframes, 9);
  EXPECT_EQ(o.weld_ba_iterations, 6);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  EXPECT_FALSE(ToSystemSettings(s).merging.enable);
  EXPECT_NE(DescribeSettings(s).find("  MapMerging: enable=0 windowKeyFrames=9 weldBAIterations=6\n"),
            std::string::npos)
      << DescribeSettings(s);
  const std::string bad = WriteTemp("bad_merging.yaml", kMinimalCamera + "MapMerging.windowKeyFrames: 0\n");
  EXPECT_EQ(test::ErrorMessage([&] { LoadSettings(bad); }),
            bad + ": key 'MapMerging.windowKeyFrames': value 0 must be in [1, 1000]");
}

void ExpectDefaults(const MapMergingOptions& o) {
  const MapMergingOptions d;
  EXPECT_EQ(o.enable, d.enable);
  EXPECT_EQ(o.window_keyframes, d.window_keyframes);
  EXPECT_EQ(o.weld_ba_iterations, d.weld_ba_iterations);
}

void ExpectDefaults(const TrackingOptions& o) {
  const TrackingOptions d;
  EXPECT_EQ(o.init_min_features, d.init_min_features);
  EXPECT_EQ(o.init_min_matches, d.init_min_matches);
  EXPECT_EQ(o.init_max_match_failures, d.init_max_match_failures);
  EXPECT_EQ(o.init_window_px, d.init_window_px);
  EXPECT_EQ(o.init_max_frames, d.init_max_frames);
  EXPECT_EQ(o.init_min_map_points, d.init_min_map_points);
  EXPECT_EQ(o.init_ba_iterations, d.init_ba_iterations);
  EXPECT_EQ(o.init_fundamental_fallback, d.init_fundamental_fallback);
  EXPECT_EQ(o.motion_model_radius_px, d.motion_model_radius_px);
  EXPECT_EQ(o.motion_model_min_matches, d.motion_model_min_matches);
  EXPECT_EQ(o.min_pose_inliers, d.min_pose_inliers);
  EXPECT_EQ(o.reference_radius_factor, d.reference_radius_factor);
  EXPECT_EQ(o.recovery_reference_radius_factor, d.recovery_reference_radius_factor);
  EXPECT_EQ(o.local_map_radius_factor, d.local_map_radius_factor);
  EXPECT_EQ(o.recovered_radius_factor, d.recovered_radius_factor);
  EXPECT_EQ(o.local_map_min_inliers, d.local_map_min_inliers);
  EXPECT_EQ(o.max_local_keyframes, d.max_local_keyframes);
  EXPECT_EQ(o.local_neighbours_per_keyframe, d.local_neighbours_per_keyframe);
  EXPECT_EQ(o.recently_lost_seconds, d.recently_lost_seconds);
  EXPECT_EQ(o.reset_max_keyframes, d.reset_max_keyframes);
  EXPECT_EQ(o.max_keyframe_interval_s, d.max_keyframe_interval_s);
  EXPECT_EQ(o.ref_ratio, d.ref_ratio);
  EXPECT_EQ(o.behind_camera_ref_ratio, d.behind_camera_ref_ratio);
  EXPECT_EQ(o.keyframe_min_inliers, d.keyframe_min_inliers);
  EXPECT_EQ(o.pose_sigma_rotation_prior_rad, d.pose_sigma_rotation_prior_rad);
  EXPECT_EQ(o.bow_reference_nn_ratio, d.bow_reference_nn_ratio);
  EXPECT_EQ(o.bow_reference_min_matches, d.bow_reference_min_matches);
  EXPECT_EQ(o.reloc_nn_ratio, d.reloc_nn_ratio);
  EXPECT_EQ(o.reloc_min_bow_matches, d.reloc_min_bow_matches);
  EXPECT_EQ(o.reloc_max_candidates, d.reloc_max_candidates);
  EXPECT_EQ(o.reloc_pnp_iterations, d.reloc_pnp_iterations);
  EXPECT_EQ(o.reloc_pnp_confidence, d.reloc_pnp_confidence);
  EXPECT_EQ(o.reloc_pnp_reprojection_px, d.reloc_pnp_reprojection_px);
  EXPECT_EQ(o.reloc_pnp_min_inliers, d.reloc_pnp_min_inliers);
  EXPECT_EQ(o.reloc_min_optimized_inliers, d.reloc_min_optimized_inliers);
  EXPECT_EQ(o.reloc_min_inliers, d.reloc_min_inliers);
  EXPECT_EQ(o.reloc_search_radius_factor, d.reloc_search_radius_factor);
  EXPECT_EQ(o.reloc_refine_radius_factor, d.reloc_refine_radius_factor);
  EXPECT_EQ(o.reloc_refine_min_inliers, d.reloc_refine_min_inliers);
}

void ExpectDefaults(const LocalMappingOptions& o) {
  const LocalMappingOptions d;
  EXPECT_EQ(o.covisibility_min_weight, d.covisibility_min_weight);
  EXPECT_EQ(o.triangulation_neighbours, d.triangulation_neighbours);
  EXPECT_EQ(o.min_baseline_depth_ratio, d.min_baseline_depth_ratio);
  EXPECT_EQ(o.max_parallax_cos, d.max_parallax_cos);
  EXPECT_EQ(o.reprojection_chi2, d.reprojection_chi2);
  EXPECT_EQ(o.scale_consistency_factor, d.scale_consistency_factor);
  EXPECT_EQ(o.culling_found_ratio, d.culling_found_ratio);
  EXPECT_EQ(o.culling_min_observations, d.culling_min_observations);
  EXPECT_EQ(o.culling_check_age, d.culling_check_age);
  EXPECT_EQ(o.culling_watch_age, d.culling_watch_age);
  EXPECT_EQ(o.fuse_neighbours, d.fuse_neighbours);
  EXPECT_EQ(o.fuse_second_neighbours, d.fuse_second_neighbours);
  EXPECT_EQ(o.fuse_radius_factor, d.fuse_radius_factor);
  EXPECT_EQ(o.local_ba_max_keyframes, d.local_ba_max_keyframes);
  EXPECT_EQ(o.local_ba_iterations, d.local_ba_iterations);
  EXPECT_EQ(o.local_ba_function_tolerance, d.local_ba_function_tolerance);
  EXPECT_EQ(o.local_ba_refine_iterations, d.local_ba_refine_iterations);
  EXPECT_EQ(o.local_ba_refine_min_outlier_fraction, d.local_ba_refine_min_outlier_fraction);
  EXPECT_EQ(o.redundant_ratio, d.redundant_ratio);
  EXPECT_EQ(o.redundant_observers, d.redundant_observers);
  EXPECT_EQ(o.queue_capacity, d.queue_capacity);
  EXPECT_EQ(o.ceres_threads, d.ceres_threads);
}

void ExpectDefaults(const ORBmatcherOptions& o) {
  const ORBmatcherOptions d;
  EXPECT_EQ(o.high_threshold, d.high_threshold);
  EXPECT_EQ(o.low_threshold, d.low_threshold);
  EXPECT_EQ(o.nn_ratio, d.nn_ratio);
  EXPECT_EQ(o.pair_nn_ratio, d.pair_nn_ratio);
  EXPECT_EQ(o.check_orientation, d.check_orientation);
  EXPECT_EQ(o.rotation_secondary_ratio, d.rotation_secondary_ratio);
  EXPECT_EQ(o.max_viewing_angle_deg, d.max_viewing_angle_deg);
  EXPECT_EQ(o.min_distance_margin, d.min_distance_margin);
  EXPECT_EQ(o.max_distance_margin, d.max_distance_margin);
  EXPECT_EQ(o.frontal_view_cos, d.frontal_view_cos);
  EXPECT_EQ(o.frontal_radius_px, d.frontal_radius_px);
  EXPECT_EQ(o.oblique_radius_px, d.oblique_radius_px);
  EXPECT_EQ(o.fuse_chi2, d.fuse_chi2);
  EXPECT_EQ(o.epipolar_chi2, d.epipolar_chi2);
  EXPECT_EQ(o.epipole_min_distance_px, d.epipole_min_distance_px);
  EXPECT_EQ(o.triangulation_keypoints_per_cell, d.triangulation_keypoints_per_cell);
}

TEST(SlamSettings, ToSystemSettingsSetsTheDerivedValues) {
  const std::string path = WriteTemp("derived.yaml", kMinimalCamera +
                                                         "System.deterministic: 1\n"
                                                         "System.backgroundThreadNice: 5\n"
                                                         "LocalMapping.covisibilityMinWeight: 21\n"
                                                         "LocalMapping.ceresThreads: 2\n"
                                                         "LoopClosing.queueCapacity: 3\n");
  const Settings settings = LoadSettings(path);
  EXPECT_EQ(settings.mapping.ceres_threads, 2);  // As read; the conversion derives.
  SystemSettings s = ToSystemSettings(settings);
  EXPECT_EQ(s.mapping.thread_nice, 5);
  EXPECT_EQ(s.loop_closing.thread_nice, 5);
  EXPECT_EQ(s.mapping.ceres_threads, 1);  // Deterministic: one Ceres thread.
  EXPECT_EQ(s.loop_closing.covisibility_min_weight, 21);
  EXPECT_EQ(s.mapping.covisibility_min_weight, 21);
  EXPECT_EQ(s.loop_closing.queue_capacity, 3u);
  EXPECT_EQ(s.mapping.queue_capacity, LocalMappingOptions().queue_capacity);
  EXPECT_NO_THROW(s.Check());

  // Threaded, the configured Ceres threads stay; hand edits re-derive.
  SystemSettings threaded = ToSystemSettings(LoadSettings(
      WriteTemp("derived_threaded.yaml", kMinimalCamera + "LocalMapping.ceresThreads: 2\n")));
  EXPECT_EQ(threaded.mapping.ceres_threads, 2);
  threaded.system.deterministic = true;
  threaded.system.background_thread_nice = 3;
  threaded.mapping.covisibility_min_weight = 30;
  ApplyDerivedOptions(&threaded);
  EXPECT_EQ(threaded.mapping.ceres_threads, 1);
  EXPECT_EQ(threaded.mapping.thread_nice, 3);
  EXPECT_EQ(threaded.loop_closing.thread_nice, 3);
  EXPECT_EQ(threaded.loop_closing.covisibility_min_weight, 30);
}

TEST(SlamSettings, BadValuesOfEverySectionInOneErrorAndDefaultsKept) {
  const std::string path = WriteTemp("bad_slam.yaml", kMinimalCamera +
                                                          "Tracking.refRatio: 1.5\n"
                                                          "Tracking.maxLocalKeyframes: -3\n"
                                                          "Tracking.relocMinInliers: 20\n"
                                                          "LocalMapping.cullingCheckAge: 5\n"
                                                          "LocalMapping.localBaIterations: \"many\"\n"
                                                          "LoopClosing.queueCapacity: 0\n"
                                                          "ORBmatcher.lowThreshold: 120\n"
                                                          "ORBmatcher.nnRatio: 0\n");
  EXPECT_EQ(test::ErrorMessage([&] { LoadSettings(path); }),
            path +
                ": key 'LoopClosing.queueCapacity': value 0 must be > 0; "
                "key 'Tracking.maxLocalKeyframes': expected a non-negative integer; "
                "key 'Tracking.refRatio': value 1.5 must be in (0, 1]; "
                "key 'Tracking.relocRefineMinInliers': must be <= Tracking.relocMinInliers; "
                "key 'LocalMapping.cullingCheckAge': value 5 must be < LocalMapping.cullingWatchAge; "
                "key 'LocalMapping.localBaIterations': expected an integer; "
                "key 'ORBmatcher.nnRatio': value 0 must be in (0, 1]; "
                "key 'ORBmatcher.highThreshold': must be >= ORBmatcher.lowThreshold (120)");

  // Section by section, a rejected value leaves the field as it was.
  SettingsReader reader(path);
  TrackingOptions tracking;
  ReadTrackingOptions(reader, &tracking);
  EXPECT_EQ(tracking.ref_ratio, TrackingOptions().ref_ratio);
  EXPECT_EQ(tracking.max_local_keyframes, TrackingOptions().max_local_keyframes);
  EXPECT_EQ(tracking.reloc_min_inliers, 20);  // Valid alone; the rules it breaks name the other keys.
  LocalMappingOptions mapping;
  ReadLocalMappingOptions(reader, &mapping);
  EXPECT_EQ(mapping.culling_check_age, LocalMappingOptions().culling_check_age);
}

TEST(SlamSettings, DescribeListsTheValuesThatDifferFromTheDefaults) {
  const std::string text = DescribeSettings(LoadSettings(kData + "orb_matcher.yaml"));
  EXPECT_NE(text.find("  Tracking: defaults\n  LocalMapping: defaults\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  ORBmatcher: highThreshold=90 lowThreshold=45 nnRatio=0.75 pairNnRatio=0.85 "
                      "checkOrientation=0 rotationSecondaryRatio=0.2 maxViewingAngleDeg=55 minDistanceMargin=0.75 "
                      "maxDistanceMargin=1.25 frontalViewCos=0.997 frontalRadiusPx=3 obliqueRadiusPx=5 fuseChi2=6.5 "
                      "epipolarChi2=4.5 epipoleMinDistancePx=12 triangulationKeypointsPerCell=3\n"),
            std::string::npos)
      << text;
}

TEST(SlamSettings, CheckNamesTheYamlKeys) {
  LoopClosingOptions loop;
  loop.min_map_keyframes = 1;
  loop.min_pnp_inliers = 50;
  EXPECT_EQ(test::ErrorMessage([&] { loop.Check(); }),
            "LoopClosing.minMapKeyFrames must be in [3, 100000]; "
            "LoopClosing.minPnPInliers must be <= LoopClosing.minBowMatches (12); "
            "LoopClosing.minTotalMatches must be >= LoopClosing.minPnPInliers (50)");
  LocalMappingOptions mapping;
  mapping.thread_nice = 20;
  EXPECT_EQ(test::ErrorMessage([&] { mapping.Check(); }), "System.backgroundThreadNice must be in [0, 19]");
  ORBmatcherOptions matcher;
  matcher.max_distance_margin = 0.5;
  EXPECT_EQ(test::ErrorMessage([&] { matcher.Check(); }), "ORBmatcher.maxDistanceMargin must be >= 1");
}

// Every key the fixtures set (all of each section's fields) is documented in
// config/reference.yaml, which shows the defaults.
TEST(SlamSettings, ReferenceFileDocumentsEveryKeyAtItsDefault) {
  std::ifstream in(std::string(FWSLAM_SOURCE_DIR) + "/config/reference.yaml");
  const std::set<std::string> words{std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
  for (const std::string fixture : {"tracking.yaml", "local_mapping.yaml", "orb_matcher.yaml", "loop_closing.yaml",
                                   "map_merging.yaml"}) {
    std::ifstream keys(kData + fixture);
    std::string line;
    while (std::getline(keys, line)) {
      const size_t colon = line.find(':');
      if (line.empty() || line[0] == '#' || line[0] == '%' || line.rfind("Camera.", 0) == 0 ||
          colon == std::string::npos) {
        continue;
      }
      EXPECT_EQ(words.count(line.substr(0, colon + 1)), 1u) << fixture << ": " << line;
    }
  }
  const Settings reference = LoadSettings(std::string(FWSLAM_SOURCE_DIR) + "/config/reference.yaml");
  ExpectDefaults(reference.tracking);
  ExpectDefaults(reference.mapping);
  ExpectDefaults(reference.matcher);
  ExpectDefaults(reference.merging);
}

}  // namespace
}  // namespace fwslam
