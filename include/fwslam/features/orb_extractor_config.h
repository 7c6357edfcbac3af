#pragma once
// Options of the ORB extractor, read from ORB-SLAM3's "ORBextractor.*" keys.

#include <string>

#include "fwslam/core/option_problems.h"

namespace fwslam {

struct ORBextractorConfig {
  int num_features = 1000;           ///< ORBextractor.nFeatures: keypoints per image.
  double scale_factor = 1.2;         ///< ORBextractor.scaleFactor: pyramid scale step (> 1).
  int num_levels = 8;                ///< ORBextractor.nLevels: pyramid levels.
  int initial_fast_threshold = 20;   ///< ORBextractor.iniThFAST: FAST threshold tried first.
  int min_fast_threshold = 7;        ///< ORBextractor.minThFAST: fallback in low-contrast cells.

  /// Ranges and the threshold order, named by their ORBextractor.* keys.
  OptionProblems Problems() const {
    OptionChecker c;
    // FAST thresholds are 8-bit intensity differences; more than 16 levels at
    // scale 1.2 shrink a 1080p image below 100 px.
    c.RequireIn(num_features, 1, 1000000, "ORBextractor.nFeatures");
    c.Require(scale_factor > 1.0, "ORBextractor.scaleFactor", "must be > 1");
    c.Require(!(scale_factor > 2.0), "ORBextractor.scaleFactor", "must be <= 2");
    c.RequireIn(num_levels, 1, 16, "ORBextractor.nLevels");
    c.RequireIn(initial_fast_threshold, 1, 255, "ORBextractor.iniThFAST");
    c.RequireIn(min_fast_threshold, 1, 255, "ORBextractor.minThFAST");
    c.Require(min_fast_threshold <= initial_fast_threshold, "ORBextractor.minThFAST",
              "must be <= ORBextractor.iniThFAST (" + std::to_string(initial_fast_threshold) + ")");
    return c.Problems();
  }
  /// Throws Error listing every problem.
  void Check() const { ThrowIfProblems(Problems()); }
};

}  // namespace fwslam
