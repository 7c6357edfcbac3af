#include "fwslam/preprocess/virtual_camera_warper.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {
// Map value for rays that miss the real image, pixels: far outside it, yet
// small enough for the fixed-point arithmetic below.
constexpr double kFarOutsidePx = 1e4;
constexpr double kMinRayDepth = 1e-9;  // Rays at or behind the real camera plane have no pixel.
}  // namespace

void VirtualCameraWarperConfig::Check() const {
  if (grid_step_px < 1) throw Error("VirtualCameraWarperConfig: grid_step_px must be >= 1");
  if (mask_erosion_px < 0) throw Error("VirtualCameraWarperConfig: mask_erosion_px must be >= 0");
}

VirtualCameraWarper::VirtualCameraWarper(const CameraModel& camera,
                                         const VirtualCameraWarperConfig& config)
    : camera_(camera.Clone()), config_(config) {
  config_.Check();
  if (camera.width <= 0 || camera.height <= 0) throw Error("VirtualCameraWarper: camera has no image size");
  // Grid nodes at u = i*step, extended past the last column so every output
  // pixel lies inside a cell.
  grid_cols_ = (camera.width - 1) / config_.grid_step_px + 2;
  grid_rows_ = (camera.height - 1) / config_.grid_step_px + 2;
}

void VirtualCameraWarper::GridMaps(const Mat3& R_real_virtual, cv::Mat* grid_x, cv::Mat* grid_y) const {
  const int step = config_.grid_step_px;
  // The exact map (the projection BuildVirtualCameraMaps evaluates per pixel)
  // at the grid nodes (i*step, j*step) only.
  grid_x->create(grid_rows_, grid_cols_, CV_32F);
  grid_y->create(grid_rows_, grid_cols_, CV_32F);
  const Mat3 H = R_real_virtual * camera_->Intrinsics().Kinv();
  for (int j = 0; j < grid_rows_; ++j) {
    for (int i = 0; i < grid_cols_; ++i) {
      const Vec3 ray = H * Vec3(i * step, j * step, 1.0);
      Vec2 px(-kFarOutsidePx, -kFarOutsidePx);
      if (ray.z() > kMinRayDepth) px = camera_->Project(ray);
      grid_x->at<float>(j, i) =
          static_cast<float>(std::clamp(px.x(), -kFarOutsidePx, kFarOutsidePx + camera_->width));
      grid_y->at<float>(j, i) =
          static_cast<float>(std::clamp(px.y(), -kFarOutsidePx, kFarOutsidePx + camera_->height));
    }
  }
}

template <typename Store>
void VirtualCameraWarper::Interpolate(const cv::Mat& grid_x, const cv::Mat& grid_y, cv::Mat* mask,
                                      Store store) const {
  const int width = camera_->width, height = camera_->height, step = config_.grid_step_px;
  mask->create(height, width, CV_8U);
  const float lo = static_cast<float>(config_.mask_erosion_px);
  const float hi_x = static_cast<float>(width - 1 - config_.mask_erosion_px);
  const float hi_y = static_cast<float>(height - 1 - config_.mask_erosion_px);
  const float inv_step = 1.0f / static_cast<float>(step);
  std::vector<float> row_x(grid_cols_), row_y(grid_cols_), xs(width), ys(width);
  for (int v = 0; v < height; ++v) {
    const int j = v / step;
    const float fy = static_cast<float>(v - j * step) * inv_step;
    const float* gx0 = grid_x.ptr<float>(j);
    const float* gx1 = grid_x.ptr<float>(j + 1);
    const float* gy0 = grid_y.ptr<float>(j);
    const float* gy1 = grid_y.ptr<float>(j + 1);
    for (int i = 0; i < grid_cols_; ++i) {
      row_x[i] = gx0[i] + fy * (gx1[i] - gx0[i]);
      row_y[i] = gy0[i] + fy * (gy1[i] - gy0[i]);
    }
    uchar* mk = mask->ptr<uchar>(v);
    for (int u0 = 0, i = 0; u0 < width; u0 += step, ++i) {
      const int u_end = std::min(width, u0 + step);
      const float x0 = row_x[i], dx = (row_x[i + 1] - row_x[i]) * inv_step;
      const float y0 = row_y[i], dy = (row_y[i + 1] - row_y[i]) * inv_step;
      for (int u = u0; u < u_end; ++u) {
        const float t = static_cast<float>(u - u0);
        const float x = x0 + t * dx, y = y0 + t * dy;
        xs[u] = x;
        ys[u] = y;
        // Erosion in source coordinates: the warp is near-identity, so this is
        // the warped border pulled in by mask_erosion_px, at no extra pass.
        mk[u] = (x >= lo && x <= hi_x && y >= lo && y <= hi_y) ? 255 : 0;
      }
    }
    store(v, xs.data(), ys.data());
  }
}

void VirtualCameraWarper::BuildMaps(const Mat3& R_real_virtual, cv::Mat* map_x, cv::Mat* map_y,
                                    cv::Mat* mask) const {
  cv::Mat grid_x, grid_y;
  GridMaps(R_real_virtual, &grid_x, &grid_y);
  map_x->create(camera_->height, camera_->width, CV_32F);
  map_y->create(camera_->height, camera_->width, CV_32F);
  const size_t row_bytes = sizeof(float) * camera_->width;
  Interpolate(grid_x, grid_y, mask, [&](int v, const float* xs, const float* ys) {
    std::memcpy(map_x->ptr<float>(v), xs, row_bytes);
    std::memcpy(map_y->ptr<float>(v), ys, row_bytes);
  });
}

void VirtualCameraWarper::BuildFixedPointMaps(const Mat3& R_real_virtual, cv::Mat* map_xy, cv::Mat* map_frac,
                                              cv::Mat* mask) const {
  cv::Mat grid_x, grid_y;
  GridMaps(R_real_virtual, &grid_x, &grid_y);
  map_xy->create(camera_->height, camera_->width, CV_16SC2);
  map_frac->create(camera_->height, camera_->width, CV_16UC1);
  // cv::remap's fixed-point format (what cv::convertMaps makes): integer pixel
  // plus a 1/INTER_TAB_SIZE sub-pixel index; quantisation <= 1/64 px.
  constexpr int kBits = cv::INTER_BITS;
  constexpr int kMask = cv::INTER_TAB_SIZE - 1;
  constexpr float kScale = static_cast<float>(cv::INTER_TAB_SIZE);
  constexpr float kOffset = 16384.0f;  // > kFarOutsidePx + any image side, a power of two.
  constexpr int kOffsetFixed = 16384 * cv::INTER_TAB_SIZE;
  const int width = camera_->width;
  Interpolate(grid_x, grid_y, mask, [&](int v, const float* xs, const float* ys) {
    short* xy = map_xy->ptr<short>(v);
    ushort* frac = map_frac->ptr<ushort>(v);
    for (int u = 0; u < width; ++u) {
      // Rounding by truncation after an offset that makes every value positive
      // (grid values are clamped to +-1e4 px): vectorises, unlike lrint.
      const int ix = static_cast<int>((xs[u] + kOffset) * kScale + 0.5f) - kOffsetFixed;
      const int iy = static_cast<int>((ys[u] + kOffset) * kScale + 0.5f) - kOffsetFixed;
      xy[2 * u] = static_cast<short>(ix >> kBits);
      xy[2 * u + 1] = static_cast<short>(iy >> kBits);
      frac[u] = static_cast<ushort>((iy & kMask) * cv::INTER_TAB_SIZE + (ix & kMask));
    }
  });
}

void VirtualCameraWarper::Warp(const cv::Mat& image, const Mat3& R_real_virtual, cv::Mat* out,
                               cv::Mat* mask) const {
  if (image.cols != camera_->width || image.rows != camera_->height)
    throw Error("VirtualCameraWarper: image size differs from the camera's");
  cv::Mat map_xy, map_frac;
  BuildFixedPointMaps(R_real_virtual, &map_xy, &map_frac, mask);
  cv::remap(image, *out, map_xy, map_frac, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
}

}  // namespace fwslam
