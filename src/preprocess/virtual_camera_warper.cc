#include "fwslam/preprocess/virtual_camera_warper.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {
// Map value for rays that miss the real image, pixels: far outside it, yet
// small enough for the fixed-point arithmetic below.
constexpr double kFarOutsidePx = 1e4;
constexpr double kMinRayDepth = 1e-9;  // Rays at or behind the real camera plane have no pixel.
// Output rows per remap band: its maps (7 bytes a pixel) stay in the L2 cache.
constexpr int kWarpBandRows = 16;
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
  lo_ = static_cast<float>(config_.mask_erosion_px);
  hi_x_ = static_cast<float>(camera.width - 1 - config_.mask_erosion_px);
  hi_y_ = static_cast<float>(camera.height - 1 - config_.mask_erosion_px);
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
void VirtualCameraWarper::Interpolate(const cv::Mat& grid_x, const cv::Mat& grid_y, int v_begin, int v_end,
                                      Store store) const {
  const int width = camera_->width, step = config_.grid_step_px;
  const float inv_step = 1.0f / static_cast<float>(step);
  std::vector<float> row_x(grid_cols_), row_y(grid_cols_), xs(width), ys(width);
  for (int v = v_begin; v < v_end; ++v) {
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
    for (int u0 = 0, i = 0; u0 < width; u0 += step, ++i) {
      const int n = std::min(width - u0, step);
      const float x0 = row_x[i], dx = (row_x[i + 1] - row_x[i]) * inv_step;
      const float y0 = row_y[i], dy = (row_y[i + 1] - row_y[i]) * inv_step;
      float* x = xs.data() + u0;
      float* y = ys.data() + u0;
      for (int t = 0; t < n; ++t) {
        x[t] = x0 + static_cast<float>(t) * dx;
        y[t] = y0 + static_cast<float>(t) * dy;
      }
    }
    store(v, xs.data(), ys.data());
  }
}

// Valid-pixel mask of one row of source coordinates. Erosion in source
// coordinates: the warp is near-identity, so this is the warped border pulled
// in by mask_erosion_px, at no extra pass.
void VirtualCameraWarper::MaskRow(const float* xs, const float* ys, uchar* mask) const {
  for (int u = 0; u < camera_->width; ++u) {
    mask[u] = (xs[u] >= lo_ && xs[u] <= hi_x_ && ys[u] >= lo_ && ys[u] <= hi_y_) ? 255 : 0;
  }
}

// One row of cv::remap's fixed-point map (what cv::convertMaps makes:
// integer pixel plus a 1/INTER_TAB_SIZE sub-pixel index, quantisation
// <= 1/64 px) and the same mask as MaskRow, in one SIMD pass.
void VirtualCameraWarper::FixedPointRow(const float* xs, const float* ys, short* xy, ushort* frac,
                                        uchar* mask) const {
  constexpr int kBits = cv::INTER_BITS;
  constexpr int kLowMask = cv::INTER_TAB_SIZE - 1;
  constexpr float kScale = static_cast<float>(cv::INTER_TAB_SIZE);
  const int width = camera_->width;
  int u = 0;
#if CV_SIMD
  constexpr int kLanes = cv::v_float32::nlanes;
  const cv::v_float32 scale = cv::vx_setall_f32(kScale);
  const cv::v_float32 lo = cv::vx_setall_f32(lo_), hi_x = cv::vx_setall_f32(hi_x_), hi_y = cv::vx_setall_f32(hi_y_);
  const cv::v_int32 low_bits = cv::vx_setall_s32(kLowMask);
  for (; u + 4 * kLanes <= width; u += 4 * kLanes) {
    cv::v_int16 inside16[2];
    for (int half = 0; half < 2; ++half) {
      cv::v_int32 ix[2], iy[2], inside[2];
      for (int k = 0; k < 2; ++k) {
        const int o = u + (2 * half + k) * kLanes;
        const cv::v_float32 x = cv::vx_load(xs + o), y = cv::vx_load(ys + o);
        ix[k] = cv::v_round(x * scale);
        iy[k] = cv::v_round(y * scale);
        inside[k] = cv::v_reinterpret_as_s32((x >= lo) & (x <= hi_x) & (y >= lo) & (y <= hi_y));
      }
      const int o = u + 2 * half * kLanes;
      cv::v_store_interleave(xy + 2 * o, cv::v_pack(ix[0] >> kBits, ix[1] >> kBits),
                             cv::v_pack(iy[0] >> kBits, iy[1] >> kBits));
      cv::v_store(frac + o, cv::v_pack_u(((iy[0] & low_bits) << kBits) | (ix[0] & low_bits),
                                         ((iy[1] & low_bits) << kBits) | (ix[1] & low_bits)));
      inside16[half] = cv::v_pack(inside[0], inside[1]);  // -1 / 0 saturate to -1 / 0.
    }
    cv::v_store(mask + u, cv::v_reinterpret_as_u8(cv::v_pack(inside16[0], inside16[1])));
  }
#endif
  for (; u < width; ++u) {
    const int ix = cvRound(xs[u] * kScale), iy = cvRound(ys[u] * kScale);
    xy[2 * u] = static_cast<short>(ix >> kBits);
    xy[2 * u + 1] = static_cast<short>(iy >> kBits);
    frac[u] = static_cast<ushort>((iy & kLowMask) * cv::INTER_TAB_SIZE + (ix & kLowMask));
    mask[u] = (xs[u] >= lo_ && xs[u] <= hi_x_ && ys[u] >= lo_ && ys[u] <= hi_y_) ? 255 : 0;
  }
}

void VirtualCameraWarper::BuildMaps(const Mat3& R_real_virtual, cv::Mat* map_x, cv::Mat* map_y,
                                    cv::Mat* mask) const {
  cv::Mat grid_x, grid_y;
  GridMaps(R_real_virtual, &grid_x, &grid_y);
  map_x->create(camera_->height, camera_->width, CV_32F);
  map_y->create(camera_->height, camera_->width, CV_32F);
  mask->create(camera_->height, camera_->width, CV_8U);
  const size_t row_bytes = sizeof(float) * camera_->width;
  Interpolate(grid_x, grid_y, 0, camera_->height, [&](int v, const float* xs, const float* ys) {
    std::memcpy(map_x->ptr<float>(v), xs, row_bytes);
    std::memcpy(map_y->ptr<float>(v), ys, row_bytes);
    MaskRow(xs, ys, mask->ptr<uchar>(v));
  });
}

void VirtualCameraWarper::BuildFixedPointMaps(const Mat3& R_real_virtual, cv::Mat* map_xy, cv::Mat* map_frac,
                                              cv::Mat* mask) const {
  cv::Mat grid_x, grid_y;
  GridMaps(R_real_virtual, &grid_x, &grid_y);
  map_xy->create(camera_->height, camera_->width, CV_16SC2);
  map_frac->create(camera_->height, camera_->width, CV_16UC1);
  mask->create(camera_->height, camera_->width, CV_8U);
  Interpolate(grid_x, grid_y, 0, camera_->height, [&](int v, const float* xs, const float* ys) {
    FixedPointRow(xs, ys, map_xy->ptr<short>(v), map_frac->ptr<ushort>(v), mask->ptr<uchar>(v));
  });
}

void VirtualCameraWarper::Warp(const cv::Mat& image, const Mat3& R_real_virtual, cv::Mat* out, cv::Mat* mask) {
  if (image.cols != camera_->width || image.rows != camera_->height)
    throw Error("VirtualCameraWarper: image size differs from the camera's");
  cv::Mat grid_x, grid_y;
  GridMaps(R_real_virtual, &grid_x, &grid_y);
  const int width = camera_->width, height = camera_->height;
  out->create(height, width, image.type());
  mask->create(height, width, CV_8U);
  // Band by band, so the band's maps stay in cache between being written and
  // read by cv::remap (the full-frame maps are 6 bytes a pixel, 12 MB at 1080p).
  map_xy_.create(kWarpBandRows, width, CV_16SC2);
  map_frac_.create(kWarpBandRows, width, CV_16UC1);
  for (int v0 = 0; v0 < height; v0 += kWarpBandRows) {
    const int v1 = std::min(height, v0 + kWarpBandRows);
    Interpolate(grid_x, grid_y, v0, v1, [&](int v, const float* xs, const float* ys) {
      FixedPointRow(xs, ys, map_xy_.ptr<short>(v - v0), map_frac_.ptr<ushort>(v - v0), mask->ptr<uchar>(v));
    });
    const cv::Range band(0, v1 - v0);
    cv::Mat out_band = out->rowRange(v0, v1);
    cv::remap(image, out_band, map_xy_.rowRange(band), map_frac_.rowRange(band), cv::INTER_LINEAR,
              cv::BORDER_CONSTANT, cv::Scalar::all(0));
  }
}

}  // namespace fwslam
