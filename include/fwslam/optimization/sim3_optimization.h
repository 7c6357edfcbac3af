#pragma once
// Refinement of a loop's Sim(3) S_1_2 (p1 = S_1_2 p2) on the reprojections of
// its correspondences, after the RANSAC of geometry/sim3_solver.h. The points
// stay fixed (each keyframe's own estimate); the residuals are
//   sqrt(info1) (pi1(S_1_2 p2) - u1)   and   sqrt(info2) (pi2(S_1_2^-1 p1) - u2)
// (4 per correspondence), so both keyframes' measurements count and an error
// in depth, the least certain coordinate, costs only what it moves a pixel.
// Two stages: Huber kernel at sqrt(chi2_threshold) on every correspondence,
// then the correspondences still inside the bound are solved again (the
// outliers of the first stage would bias the second).

#include <vector>

#include "fwslam/geometry/camera_model.h"
#include "fwslam/geometry/sim3.h"
#include "fwslam/geometry/sim3_solver.h"

namespace fwslam {

struct Sim3RefinementOptions {
  int first_iterations = 5;       ///< LM iterations with every correspondence (ORB-SLAM: 5).
  int second_iterations = 10;     ///< LM iterations on the first stage's inliers (ORB-SLAM: 10).
  double chi2_threshold = 9.21;   ///< Per keyframe, chi-square 2 dof 99 %: inlier bound and Huber width.
  void Check() const;
};

struct Sim3RefinementResult {
  Sim3 S_1_2;
  std::vector<bool> inliers;  ///< Per correspondence, after the second stage.
  int num_inliers = 0;
  double initial_cost = 0.0;  ///< Ceres cost of the first stage's start.
  double final_cost = 0.0;
};

/// Throws Error on bad options or non-finite input. Correspondences whose
/// point lies behind a camera under `initial` are outliers from the start.
Sim3RefinementResult RefineSim3(const std::vector<Sim3Correspondence>& correspondences,
                                const PinholeIntrinsics& intrinsics1, const PinholeIntrinsics& intrinsics2,
                                const Sim3& initial, const Sim3RefinementOptions& options = {});

}  // namespace fwslam
