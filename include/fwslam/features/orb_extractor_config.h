#pragma once
// Options of the ORB extractor, read from ORB-SLAM3's "ORBextractor.*" keys.

#include <string>

#include "fwslam/core/error.h"

namespace fwslam {

struct ORBextractorConfig {
  int num_features = 1000;           ///< ORBextractor.nFeatures: keypoints per image.
  double scale_factor = 1.2;         ///< ORBextractor.scaleFactor: pyramid scale step (> 1).
  int num_levels = 8;                ///< ORBextractor.nLevels: pyramid levels.
  int initial_fast_threshold = 20;   ///< ORBextractor.iniThFAST: FAST threshold tried first.
  int min_fast_threshold = 7;        ///< ORBextractor.minThFAST: fallback in low-contrast cells.

  /// Throws Error describing the first inconsistent option.
  void Check() const {
    if (num_features < 1) throw Error("ORBextractor.nFeatures must be >= 1");
    if (!(scale_factor > 1.0 && scale_factor <= 2.0)) throw Error("ORBextractor.scaleFactor must be in (1, 2]");
    if (num_levels < 1 || num_levels > 16) throw Error("ORBextractor.nLevels must be in [1, 16]");
    if (min_fast_threshold < 1 || initial_fast_threshold < min_fast_threshold)
      throw Error("ORBextractor thresholds need 1 <= minThFAST <= iniThFAST");
  }
};

}  // namespace fwslam
