#pragma once
// The settings sections of the SLAM system's own options: System.*
// (SystemConfig), Tracking.* (TrackingOptions), LocalMapping.*
// (LocalMappingOptions), LoopClosing.* (LoopClosingOptions), MapMerging.*
// (MapMergingOptions) and ORBmatcher.* (ORBmatcherOptions). A key is the section name and the field's name in
// camelCase (Tracking.motionModelRadiusPx is motion_model_radius_px);
// config/reference.yaml lists every key with its unit, range and default.
// Each reader leaves the defaults where keys are absent and records every
// wrong type or rejected value in `reader` (ranges: the struct's Problems()).

#include <string>

#include "fwslam/config/settings_reader.h"
#include "fwslam/matching/orb_matcher.h"
#include "fwslam/slam/slam_options.h"
#include "fwslam/slam/system_config.h"

namespace fwslam {

/// System.*
void ReadSystemConfig(SettingsReader& reader, SystemConfig* config);
/// Tracking.*: every field.
void ReadTrackingOptions(SettingsReader& reader, TrackingOptions* options);
/// LocalMapping.*: every field but thread_nice (derived: ApplyDerivedOptions).
void ReadLocalMappingOptions(SettingsReader& reader, LocalMappingOptions* options);
/// LoopClosing.*: every field but covisibility_min_weight and thread_nice (derived).
void ReadLoopClosingOptions(SettingsReader& reader, LoopClosingOptions* options);
/// MapMerging.*: every field.
void ReadMapMergingOptions(SettingsReader& reader, MapMergingOptions* options);
/// ORBmatcher.*: every field.
void ReadORBmatcherOptions(SettingsReader& reader, ORBmatcherOptions* options);

/// One indented log line per section, "  Tracking: refRatio=0.85 ..." with the
/// values that differ from the defaults ("  Tracking: defaults" when none).
std::string DescribeTrackingOptions(const TrackingOptions& options);
std::string DescribeLocalMappingOptions(const LocalMappingOptions& options);
std::string DescribeORBmatcherOptions(const ORBmatcherOptions& options);
std::string DescribeMapMergingOptions(const MapMergingOptions& options);

}  // namespace fwslam
