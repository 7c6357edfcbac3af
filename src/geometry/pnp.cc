#include "fwslam/geometry/pnp.h"

// OpenCV's Eigen helpers need Eigen first (types.h, via pnp.h).
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace fwslam {

PnPRansacResult SolvePnPRansac(const std::vector<cv::Point3d>& object_points,
                               const std::vector<cv::Point2d>& image_points, const PinholeIntrinsics& intrinsics,
                               const PnPRansacOptions& options) {
  PnPRansacResult result;
  if (object_points.size() < 4 || object_points.size() != image_points.size()) return result;
  cv::Mat rvec;
  cv::Mat tvec;
  result.found = cv::solvePnPRansac(object_points, image_points, intrinsics.CvK(), cv::noArray(), rvec, tvec, false,
                                    options.iterations, options.reprojection_px, options.confidence, result.inliers,
                                    cv::SOLVEPNP_EPNP);
  if (!result.found) return result;
  cv::Mat R_cv;
  cv::Rodrigues(rvec, R_cv);
  Mat3 R;
  Vec3 t;
  cv::cv2eigen(R_cv, R);
  cv::cv2eigen(tvec, t);
  result.T_c_w = MakeSE3(Quat(R), t);
  return result;
}

}  // namespace fwslam
