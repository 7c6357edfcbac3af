#pragma once
// The SLAM System's settings from a parsed settings file: the one place that
// maps io's Settings onto slam's SystemSettings (tracking and mapping options
// keep their defaults; no settings section reads them yet; LoopClosing.* is read).

#include "fwslam/io/settings.h"
#include "fwslam/slam/slam_options.h"

namespace fwslam {

SystemSettings ToSystemSettings(const Settings& settings);

}  // namespace fwslam
