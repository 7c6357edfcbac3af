// VisualOdometry: see visual_odometry.h.

#include "fwslam/slam/visual_odometry.h"

#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace fwslam {

void VisualOdometry::Observe(double timestamp, const SE3& T_c_w) {
  history_.push_back({timestamp, T_c_w.inverse().translation()});
  while (history_.size() > 2 && history_.back().timestamp - history_[1].timestamp >= options_.velocity_window_s) {
    history_.pop_front();
  }
}

Vec3 VisualOdometry::MeanVelocity() const {
  if (history_.size() < 2) return Vec3::Zero();
  const double dt = history_.back().timestamp - history_.front().timestamp;
  if (!(dt > 0)) return Vec3::Zero();
  return (history_.back().centre_w - history_.front().centre_w) / dt;
}

std::optional<Mat3> VisualOdometry::PairRotation(const Frame& last, const Frame& current) const {
  std::vector<Vec2> positions(last.NumFeatures());
  for (size_t i = 0; i < last.NumFeatures(); ++i) {
    const cv::KeyPoint& kp = last.UndistortedKeypoint(i);
    positions[i] = Vec2(kp.pt.x, kp.pt.y);
  }
  const std::vector<int> matches =
      matcher_.SearchForInitialization(last, current, &positions, options_.search_window_px);
  std::vector<cv::Point2d> points_last, points_current;
  for (size_t i = 0; i < matches.size(); ++i) {
    if (matches[i] < 0) continue;
    const cv::KeyPoint& a = last.UndistortedKeypoint(i);
    const cv::KeyPoint& b = current.UndistortedKeypoint(static_cast<size_t>(matches[i]));
    points_last.emplace_back(a.pt.x, a.pt.y);
    points_current.emplace_back(b.pt.x, b.pt.y);
  }
  if (static_cast<int>(points_last.size()) < options_.min_matches) return std::nullopt;
  const cv::Mat K = current.Intrinsics().CvK();
  cv::Mat inliers;
  const cv::Mat E =
      cv::findEssentialMat(points_last, points_current, K, cv::RANSAC, 0.999, options_.ransac_threshold_px, inliers);
  if (E.rows != 3 || E.cols != 3) return std::nullopt;  // Several solutions stacked, or none.
  cv::Mat R, t;
  if (cv::recoverPose(E, points_last, points_current, K, R, t, inliers) < options_.min_matches) return std::nullopt;
  Mat3 R_cur_last;
  cv::cv2eigen(R, R_cur_last);
  return R_cur_last;
}

SE3 VisualOdometry::Estimate(const Frame& last, const Frame& current, const std::optional<Mat3>& measured_R_cur_last,
                             const std::optional<Mat3>& predicted_R_cur_last) const {
  std::optional<Mat3> R_cur_last = measured_R_cur_last;
  if (!R_cur_last) R_cur_last = PairRotation(last, current);
  if (!R_cur_last) R_cur_last = predicted_R_cur_last.value_or(Mat3::Identity());
  const Mat3 R_cur_w = *R_cur_last * last.T_c_w().rotation();
  const Vec3 centre_w = last.T_w_c().translation() + MeanVelocity() * (current.Timestamp() - last.Timestamp());
  SE3 T_c_w = SE3::Identity();
  T_c_w.linear() = R_cur_w;
  T_c_w.translation() = -R_cur_w * centre_w;
  return T_c_w;
}

}  // namespace fwslam
