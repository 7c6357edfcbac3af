#pragma once
// Robust fit of the 3-DoF rotation that a purely rotating pinhole camera
// produces between two frames, from matched rays (the stabilizer feeds it
// Farneback flow sampled on a grid). Translation-induced flow is treated as
// noise: it is small and smooth next to flapping jitter, and whatever bias it
// leaves is a slow drift the path filter keeps in the smooth path.

#include <vector>

#include "fwslam/core/types.h"

namespace fwslam {

struct RotationFitConfig {
  double huber_px = 1.0;    ///< Huber threshold of the reprojection residual, full-resolution pixels.
  int iterations = 6;       ///< Gauss-Newton / IRLS iterations (converges in 3-4 for a few degrees).
  double inlier_px = 3.0;   ///< Residual below which a sample counts as an inlier (diagnostic).
  void Check() const;
};

struct RotationFitResult {
  Mat3 R_curr_prev = Mat3::Identity();  ///< ray_curr ~ R_curr_prev * ray_prev.
  double rms_px = 0.0;                  ///< RMS residual of the inliers, pixels.
  double inlier_fraction = 0.0;
  bool valid = false;                   ///< False with fewer than 3 samples.
};

/// rays_prev[i] and rays_curr[i] are the undistorted rays (z = 1) of one point
/// in the previous and the current frame; focal_px converts normalized
/// residuals to pixels for the Huber threshold.
RotationFitResult FitRotation(const std::vector<Vec3>& rays_prev, const std::vector<Vec3>& rays_curr,
                              double focal_px, const RotationFitConfig& config);

}  // namespace fwslam
