#pragma once
// Camera pose from 2D-3D matches: EPnP inside cv::solvePnPRansac, returned as
// our SE3. Used by relocalization (a frame against a candidate keyframe's
// points) and by loop verification (a keyframe against the loop side's).
// OpenCV seeds its RANSAC identically on every call: the result is
// deterministic for the same input.

#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_model.h"

namespace fwslam {

struct PnPRansacOptions {
  int iterations = 100;
  float reprojection_px = 3.0f;  ///< Inlier bound on the reprojection error, pixels.
  double confidence = 0.99;
};

struct PnPRansacResult {
  bool found = false;
  SE3 T_c_w = SE3::Identity();
  std::vector<int> inliers;  ///< Indices into the matches.
};

/// `image_points` are undistorted pixels of the pinhole `intrinsics`.
PnPRansacResult SolvePnPRansac(const std::vector<cv::Point3d>& object_points,
                               const std::vector<cv::Point2d>& image_points, const PinholeIntrinsics& intrinsics,
                               const PnPRansacOptions& options);

}  // namespace fwslam
