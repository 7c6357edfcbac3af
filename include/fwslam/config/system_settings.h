#pragma once
// The SLAM System's settings from a parsed settings file: the one place that
// maps config's Settings onto slam's SystemSettings, and the one place that
// sets the option values derived from other sections (System constructs its
// threads with the options exactly as given).

#include "fwslam/config/settings.h"
#include "fwslam/slam/slam_options.h"

namespace fwslam {

/// Copies every section and applies ApplyDerivedOptions.
SystemSettings ToSystemSettings(const Settings& settings);

/// Sets the derived values from the sections they follow:
///  - mapping.thread_nice and loop_closing.thread_nice = System.backgroundThreadNice;
///  - mapping.ceres_threads = 1 with System.deterministic (a repeatable local BA);
///  - loop_closing.covisibility_min_weight = LocalMapping.covisibilityMinWeight
///    (LoopClosing refreshes connections the way the mapper does).
/// Code that edits a SystemSettings by hand after ToSystemSettings (tests,
/// benchmarks flipping System.deterministic) calls it again.
void ApplyDerivedOptions(SystemSettings* settings);

}  // namespace fwslam
