#include "fwslam/config/system_settings.h"

namespace fwslam {

SystemSettings ToSystemSettings(const Settings& settings) {
  SystemSettings out;
  out.camera = settings.camera;
  out.fps = settings.fps;
  out.orb = settings.orb;
  out.preprocess = settings.preprocess;
  out.system = settings.system;
  out.tracking = settings.tracking;
  out.mapping = settings.mapping;
  out.loop_closing = settings.loop_closing;
  out.merging = settings.merging;
  out.matcher = settings.matcher;
  ApplyDerivedOptions(&out);
  return out;
}

void ApplyDerivedOptions(SystemSettings* settings) {
  const SystemConfig& system = settings->system;
  settings->mapping.thread_nice = system.background_thread_nice;
  settings->loop_closing.thread_nice = system.background_thread_nice;
  if (system.deterministic) settings->mapping.ceres_threads = 1;
  settings->loop_closing.covisibility_min_weight = settings->mapping.covisibility_min_weight;
}

}  // namespace fwslam
