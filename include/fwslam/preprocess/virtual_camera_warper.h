#pragma once
// Renders the undistorted image of a virtual pinhole camera that shares the
// real camera's centre and intrinsics but is rotated by R_real_virtual, with
// ONE bilinear remap that both undistorts the lens and applies K R K^-1.
//
// The exact per-pixel map (BuildVirtualCameraMaps) costs a lens projection per
// pixel, too slow at 1920x1080 per frame. The map is smooth (a near-identity
// homography composed with a low-order distortion polynomial), so it is
// evaluated exactly on a coarse grid and interpolated bilinearly in between;
// the bilinear error is about step^2/8 times the map's second derivative:
// for a 16 px step at most 0.011 px at 1920x1080 and 0.031 px at 640x360,
// also at the 10 degree largest correction (tested below 0.02 / 0.05 px).

#include <memory>

#include <opencv2/core.hpp>

#include "fwslam/geometry/camera_model.h"

namespace fwslam {

struct VirtualCameraWarperConfig {
  int grid_step_px = 16;      ///< Coarse map grid spacing, output pixels.
  int mask_erosion_px = 3;    ///< Valid-pixel mask kept this far inside the warped border, pixels.
  void Check() const;
};

class VirtualCameraWarper {
 public:
  VirtualCameraWarper(const CameraModel& camera, const VirtualCameraWarperConfig& config);

  /// Dense maps for cv::remap (CV_32F, output size = camera size) and the
  /// CV_8U mask (255 = valid) for the given rotation.
  void BuildMaps(const Mat3& R_real_virtual, cv::Mat* map_x, cv::Mat* map_y, cv::Mat* mask) const;
  /// The same maps in cv::remap's fixed-point form (CV_16SC2 + CV_16UC1), as
  /// Warp uses them: no conversion pass, half the memory traffic.
  void BuildFixedPointMaps(const Mat3& R_real_virtual, cv::Mat* map_xy, cv::Mat* map_frac, cv::Mat* mask) const;
  /// Warps `image` (grey or colour, the real camera's size) into `out`.
  /// Reuses the warper's map buffers (no per-frame allocation and page
  /// faults), so one warper serves one thread.
  void Warp(const cv::Mat& image, const Mat3& R_real_virtual, cv::Mat* out, cv::Mat* mask);

  const PinholeIntrinsics& Intrinsics() const { return camera_->Intrinsics(); }

 private:
  void GridMaps(const Mat3& R_real_virtual, cv::Mat* grid_x, cv::Mat* grid_y) const;
  /// Bilinear interpolation of the grid maps; store(v, xs, ys) per row.
  template <typename Store>
  void Interpolate(const cv::Mat& grid_x, const cv::Mat& grid_y, int v_begin, int v_end, Store store) const;
  void MaskRow(const float* xs, const float* ys, uchar* mask) const;
  void FixedPointRow(const float* xs, const float* ys, short* xy, ushort* frac, uchar* mask) const;

  std::unique_ptr<CameraModel> camera_;
  VirtualCameraWarperConfig config_;
  int grid_cols_ = 0;
  int grid_rows_ = 0;
  float lo_ = 0, hi_x_ = 0, hi_y_ = 0;  ///< Valid source coordinates of the mask, pixels.
  cv::Mat map_xy_, map_frac_;            ///< Warp's map buffers (one band of rows), reused.
};

}  // namespace fwslam
