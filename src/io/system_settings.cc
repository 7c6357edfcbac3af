#include "fwslam/io/system_settings.h"

namespace fwslam {

SystemSettings ToSystemSettings(const Settings& settings) {
  SystemSettings out;
  out.camera = settings.camera;
  out.fps = settings.fps;
  out.orb = settings.orb;
  out.preprocess = settings.preprocess;
  out.system = settings.system;
  out.loop_closing = settings.loop_closing;
  return out;
}

}  // namespace fwslam
