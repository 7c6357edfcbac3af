#pragma once
// Reads what the preprocess tests need from a fw_synth sequence folder
// (DEVELOPERS.md layout): images, camera.yaml, groundtruth.txt,
// groundtruth_smooth.txt and the true flapping frequency from meta.json.

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_model.h"

namespace fwslam {
namespace testing {

struct RenderedSequence {
  std::string dir;
  double fps = 30.0;
  std::unique_ptr<PinholeRadTanCamera> camera;
  std::vector<double> times;
  std::vector<std::string> image_paths;
  std::vector<SE3> T_w_c;          ///< groundtruth.txt (jitter included).
  std::vector<SE3> T_w_c_smooth;   ///< groundtruth_smooth.txt.
  std::vector<double> flap_hz;     ///< meta.json flap_frequency_hz (0 without jitter).
  bool jitter = false;             ///< meta.json jitter_enabled.
};

/// Throws fwslam::Error naming the file at fault.
RenderedSequence LoadRenderedSequence(const std::string& dir);

}  // namespace testing
}  // namespace fwslam
