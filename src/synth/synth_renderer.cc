#include "fwslam/synth/synth_renderer.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "synth_random.h"

namespace fwslam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kGridStepPx = 8;          // Spacing of the per-pixel ground quantities' coarse grid, px.
constexpr int kCanvasPadPx = 8;         // Canvas margin beyond the distorted field of view (covers blur shifts), px.
constexpr double kNearPlaneM = 0.25;    // Faces are clipped at this depth, m.
// Mip level = log2 of the pixel footprint in texels (geometric mean of its
// axes) plus a bias. The Gaussian pyramid is already band-limited below its
// sample spacing, so one level finer than the footprint matches a 4x4
// supersampled reference best (test FarGroundDoesNotAlias) without aliasing.
constexpr double kGroundMipBias = -1.0;  // Trilinear (two levels blended).
constexpr double kFaceMipBias = -0.5;    // Nearest level per face (rounded).
constexpr uint64_t kIlluminationStream = 301;
constexpr int kShift = 4;               // Sub-pixel bits of the polygon masks.
constexpr double kJumpRampS = 0.15;     // Auto-exposure step duration, s.
constexpr double kExposureDrift = 0.1;  // Outdoor: slow exposure drift amplitude, fraction...
constexpr double kExposureDriftPeriodS = 11.0;  // ...and its period, s.

double SmoothStep01(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// Sutherland-Hodgman clip of a polygon (camera-frame points with their face
// coordinates) against z >= kNearPlaneM.
struct ClipVertex {
  Vec3 p_c;
  Vec2 q;
};
std::vector<ClipVertex> ClipNear(const std::vector<ClipVertex>& in) {
  std::vector<ClipVertex> out;
  const size_t n = in.size();
  for (size_t i = 0; i < n; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % n];
    const bool a_in = a.p_c.z() >= kNearPlaneM, b_in = b.p_c.z() >= kNearPlaneM;
    if (a_in) out.push_back(a);
    if (a_in != b_in) {
      const double s = (kNearPlaneM - a.p_c.z()) / (b.p_c.z() - a.p_c.z());
      out.push_back({a.p_c + s * (b.p_c - a.p_c), a.q + s * (b.q - a.q)});
    }
  }
  return out;
}

template <typename P>
double PolygonArea(const std::vector<P>& points) {
  double twice = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const P& a = points[i];
    const P& b = points[(i + 1) % points.size()];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * std::abs(twice);
}

cv::Matx33d ToMatx(const Mat3& m) {
  cv::Matx33d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = m(r, c);
  return out;
}

// canvas = canvas * (1 - a) + (patch * gain + add) * a, with a = mask / 255.
void BlendPatch(const cv::Mat& patch, const cv::Mat& mask, float gain, const cv::Vec3f& add, cv::Mat canvas_roi) {
  for (int y = 0; y < patch.rows; ++y) {
    const cv::Vec3b* src = patch.ptr<cv::Vec3b>(y);
    const uchar* m = mask.ptr<uchar>(y);
    cv::Vec3b* dst = canvas_roi.ptr<cv::Vec3b>(y);
    for (int x = 0; x < patch.cols; ++x) {
      if (m[x] == 0) continue;
      const float a = m[x] * (1.0f / 255.0f);
      for (int c = 0; c < 3; ++c) {
        const float value = src[x][c] * gain + add[c];
        dst[x][c] = cv::saturate_cast<uchar>(dst[x][c] + a * (value - dst[x][c]));
      }
    }
  }
}

}  // namespace

PinholeRadTanCamera MakeSynthCamera(const SynthOptions& options) {
  PinholeIntrinsics intrinsics;
  intrinsics.fx = intrinsics.fy = options.focal_ratio * options.width;
  intrinsics.cx = 0.5 * (options.width - 1);
  intrinsics.cy = 0.5 * (options.height - 1);
  PinholeRadTanCamera::Distortion d;
  d.k1 = options.k1, d.k2 = options.k2, d.p1 = options.p1, d.p2 = options.p2, d.k3 = options.k3;
  return PinholeRadTanCamera(intrinsics, d, options.width, options.height);
}

struct SynthRenderer::GroundMaps {
  cv::Mat level;       // CV_32F canvas size: mip level (fractional, clamped to the pyramid).
  cv::Mat multiplier;  // CV_32F: ground colour factor (cloud shade, haze transmission).
  cv::Mat addend;      // CV_32FC3: haze / sky colour added.
  cv::Mat coarse_level;  // The coarse grid of `level`, for the per-level regions.
};

SynthRenderer::SynthRenderer(const SynthOptions& options)
    : options_(options), camera_(MakeSynthCamera(options)), trajectory_(options) {
  options_.Check();
  scene_ = std::make_unique<SynthScene>(options_, trajectory_);

  // Canvas: the pinhole view covering every distorted pixel's ray.
  const PinholeIntrinsics& k = camera_.Intrinsics();
  double u_min = 1e300, u_max = -1e300, v_min = 1e300, v_max = -1e300;
  auto extend = [&](double u, double v) {
    const Vec3 ray = camera_.Unproject(Vec2(u, v));
    const Vec2 px = k.Project(ray);
    u_min = std::min(u_min, px.x()), u_max = std::max(u_max, px.x());
    v_min = std::min(v_min, px.y()), v_max = std::max(v_max, px.y());
  };
  for (int u = 0; u < options_.width; ++u) extend(u, 0), extend(u, options_.height - 1);
  for (int v = 0; v < options_.height; ++v) extend(0, v), extend(options_.width - 1, v);
  const double left = std::floor(u_min) - kCanvasPadPx, top = std::floor(v_min) - kCanvasPadPx;
  canvas_ = k;
  canvas_.cx = k.cx - left;
  canvas_.cy = k.cy - top;
  canvas_size_ = cv::Size(static_cast<int>(std::ceil(u_max) + kCanvasPadPx - left) + 1,
                          static_cast<int>(std::ceil(v_max) + kCanvasPadPx - top) + 1);

  cv::Mat map_x(options_.height, options_.width, CV_32F), map_y(options_.height, options_.width, CV_32F);
  vignette_.create(options_.height, options_.width, CV_32F);
  const double r_corner2 = k.cx * k.cx + k.cy * k.cy;
  for (int v = 0; v < options_.height; ++v) {
    for (int u = 0; u < options_.width; ++u) {
      const Vec2 px = canvas_.Project(camera_.Unproject(Vec2(u, v)));
      map_x.at<float>(v, u) = static_cast<float>(px.x());
      map_y.at<float>(v, u) = static_cast<float>(px.y());
      const double r2 = ((u - k.cx) * (u - k.cx) + (v - k.cy) * (v - k.cy)) / r_corner2;
      vignette_.at<float>(v, u) = static_cast<float>(1.0 - options_.vignetting * r2);
    }
  }
  cv::convertMaps(map_x, map_y, distort_map1_, distort_map2_, CV_16SC2);

  // Illumination: auto-exposure steps (outdoor) pulled back towards gain 1.
  SynthRandom random(options_.seed, kIlluminationStream);
  illumination_phase_ = random.Uniform(0, 2 * kPi);
  if (options_.illumination == "outdoor") {
    double gain = 1.0;
    for (double t = random.Uniform(0.5, 3.0); t < trajectory_.Duration() + 1.0; t += random.Uniform(1.5, 4.5)) {
      double step = random.Uniform(0.08, 0.22);
      if (gain > 1.05 || (gain >= 0.95 && random.Uniform() < 0.5)) step = -step;
      gain *= 1.0 + step;
      exposure_jumps_.emplace_back(t, step);
    }
  }
}

double SynthRenderer::ExposureGain(double t) const {
  if (options_.illumination == "outdoor") {
    double gain = 1.0 + kExposureDrift * std::sin(2 * kPi * t / kExposureDriftPeriodS + illumination_phase_);
    for (const auto& [time, step] : exposure_jumps_) gain *= 1.0 + step * SmoothStep01((t - time) / kJumpRampS);
    return gain;
  }
  if (options_.illumination == "dark-alternating") {
    // Bright and dark stretches of dark_stretch_s each with 0.3 s transitions.
    constexpr double kRampS = 0.3;
    const double period_s = 2.0 * options_.dark_stretch_s, dark_gain = options_.dark_light;
    const double phase = std::fmod(t + illumination_phase_ / (2 * kPi) * period_s, period_s);
    const double into_dark = SmoothStep01((phase - 0.5 * period_s) / kRampS) - SmoothStep01((phase - period_s + kRampS) / kRampS);
    return (1.0 - (1.0 - dark_gain) * into_dark) *
           (1.0 + 0.5 * kExposureDrift * std::sin(2 * kPi * t / kExposureDriftPeriodS));
  }
  return 1.0;
}

double SynthRenderer::AutoExposureGain(double t) const {
  if (options_.auto_exposure_tau_s <= 0) return 1.0;
  // Integrates d(gain)/dt = (target - gain) / tau from gain 1 at t = 0 with
  // steps much shorter than tau (explicit Euler is then accurate enough).
  constexpr double kStepsPerTau = 20.0;
  const double tau = options_.auto_exposure_tau_s, dt = tau / kStepsPerTau;
  double gain = 1.0;
  for (double s = 0; s < t; s += dt) {
    const double target = std::min(1.0 / ExposureGain(s), options_.auto_exposure_max_gain);
    gain += std::min(dt, t - s) / tau * (target - gain);
  }
  return gain;
}

void SynthRenderer::ComputeGroundMaps(const SE3& T_w_c, double t, GroundMaps* maps) const {
  const int gw = (canvas_size_.width + kGridStepPx - 1) / kGridStepPx;
  const int gh = (canvas_size_.height + kGridStepPx - 1) / kGridStepPx;
  const MipTexture& ground = scene_->Ground();
  const float max_level = static_cast<float>(ground.levels.size() - 1);
  cv::Mat level(gh, gw, CV_32F), multiplier(gh, gw, CV_32F), addend(gh, gw, CV_32FC3);
  const Mat3 R = T_w_c.linear();
  const Vec3 c = T_w_c.translation();
  const Mat3 Kinv = canvas_.Kinv();
  const Vec3 du = R.col(0) / canvas_.fx, dv = R.col(1) / canvas_.fy;
  const cv::Vec3f horizon = scene_->HorizonColour();
  for (int j = 0; j < gh; ++j) {
    for (int i = 0; i < gw; ++i) {
      // Node positions follow cv::resize's pixel-centre convention.
      const double u = (i + 0.5) * kGridStepPx - 0.5, v = (j + 0.5) * kGridStepPx - 0.5;
      const Vec3 d = R * (Kinv * Vec3(u, v, 1.0));
      if (d.z() < -1e-9 && c.z() > 0) {
        const double depth = -c.z() / d.z();
        const Vec3 X = c + depth * d;
        // Footprint of one pixel on the ground (m per px along u and v), in texels.
        const Vec3 ju = depth * (du - d * (du.z() / d.z())) / ground.texel_m;
        const Vec3 jv = depth * (dv - d * (dv.z() / d.z())) / ground.texel_m;
        const double a = ju.head<2>().squaredNorm(), b = ju.head<2>().dot(jv.head<2>()), cc = jv.head<2>().squaredNorm();
        const double mean = 0.5 * (a + cc), spread = std::sqrt(0.25 * (a - cc) * (a - cc) + b * b);
        const double s_max = std::sqrt(mean + spread), s_min = std::sqrt(std::max(mean - spread, 1e-12));
        const double lam = 0.5 * std::log2(s_max * s_min) + kGroundMipBias;
        level.at<float>(j, i) = std::clamp(static_cast<float>(lam), 0.0f, max_level);
        const double haze = 1.0 - std::exp(-depth * d.norm() / options_.visibility_m);
        multiplier.at<float>(j, i) = static_cast<float>(scene_->CloudShade(X.x(), X.y(), t) * (1.0 - haze));
        addend.at<cv::Vec3f>(j, i) = horizon * static_cast<float>(haze);
      } else {
        level.at<float>(j, i) = max_level;
        multiplier.at<float>(j, i) = 0.0f;
        addend.at<cv::Vec3f>(j, i) = scene_->SkyColour(d);
      }
    }
  }
  const cv::Size big(gw * kGridStepPx, gh * kGridStepPx);
  const cv::Rect crop(0, 0, canvas_size_.width, canvas_size_.height);
  cv::Mat level_big, multiplier_big, addend_big;  // Separate buffers: the maps are views into them.
  cv::resize(level, level_big, big, 0, 0, cv::INTER_LINEAR);
  maps->level = level_big(crop);
  cv::resize(multiplier, multiplier_big, big, 0, 0, cv::INTER_LINEAR);
  maps->multiplier = multiplier_big(crop);
  cv::resize(addend, addend_big, big, 0, 0, cv::INTER_LINEAR);
  maps->addend = addend_big(crop);
  maps->coarse_level = level;
}

void SynthRenderer::DrawGround(const SE3& T_w_c, const GroundMaps& maps, cv::Mat* canvas) const {
  const MipTexture& ground = scene_->Ground();
  const cv::Mat& coarse = maps.coarse_level;
  double lo = 0, hi = 0;
  cv::minMaxLoc(coarse, &lo, &hi);
  const int first = static_cast<int>(std::floor(lo));
  const int last = std::min(static_cast<int>(std::ceil(hi)), static_cast<int>(ground.levels.size()) - 1);
  const Vec3 c = T_w_c.translation();
  Mat3 M;
  M << -c.z(), 0, c.x(), 0, -c.z(), c.y(), 0, 0, 1;  // World ray -> ground point (x, y, 1), homogeneous.
  const Mat3 pixel_to_ground = M * T_w_c.linear() * canvas_.Kinv();
  cv::Mat ground_bgr(canvas_size_, CV_8UC3, cv::Scalar::all(0));
  cv::Mat patch;
  for (int L = first; L <= last; ++L) {
    // Region where level L has weight: level value in [L - 1, L + 1).
    int x0 = coarse.cols, x1 = -1, y0 = coarse.rows, y1 = -1;
    for (int j = 0; j < coarse.rows; ++j) {
      const float* row = coarse.ptr<float>(j);
      for (int i = 0; i < coarse.cols; ++i) {
        if (row[i] >= L - 1 && row[i] < L + 1 + (L == last ? 1 : 0)) {
          x0 = std::min(x0, i), x1 = std::max(x1, i), y0 = std::min(y0, j), y1 = std::max(y1, j);
        }
      }
    }
    if (x1 < 0) continue;
    const cv::Rect roi = cv::Rect((x0 - 1) * kGridStepPx, (y0 - 1) * kGridStepPx, (x1 - x0 + 3) * kGridStepPx,
                                  (y1 - y0 + 3) * kGridStepPx) & cv::Rect(cv::Point(0, 0), canvas_size_);
    const double texel = ground.texel_m * std::ldexp(1.0, L);
    Mat3 A;
    A << 1 / texel, 0, -scene_->GroundOrigin().x() / texel, 0, 1 / texel, -scene_->GroundOrigin().y() / texel, 0, 0, 1;
    Mat3 T;
    T << 1, 0, roi.x, 0, 1, roi.y, 0, 0, 1;
    const Mat3 H = A * pixel_to_ground * T;
    cv::warpPerspective(ground.levels[L], patch, cv::Mat(ToMatx(H)), roi.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                        cv::BORDER_REFLECT_101);
    for (int y = 0; y < roi.height; ++y) {
      const float* lam = maps.level.ptr<float>(roi.y + y) + roi.x;
      const cv::Vec3b* src = patch.ptr<cv::Vec3b>(y);
      cv::Vec3b* dst = ground_bgr.ptr<cv::Vec3b>(roi.y + y) + roi.x;
      for (int x = 0; x < roi.width; ++x) {
        if (lam[x] >= L + 1) continue;
        const float a = std::min(1.0f, lam[x] - L + 1);
        if (a <= 0) continue;
        if (a >= 1) {
          dst[x] = src[x];
        } else {
          for (int ch = 0; ch < 3; ++ch) dst[x][ch] = cv::saturate_cast<uchar>(dst[x][ch] + a * (src[x][ch] - dst[x][ch]));
        }
      }
    }
  }
  canvas->create(canvas_size_, CV_8UC3);
  for (int y = 0; y < canvas_size_.height; ++y) {
    const cv::Vec3b* g = ground_bgr.ptr<cv::Vec3b>(y);
    const float* m = maps.multiplier.ptr<float>(y);
    const cv::Vec3f* add = maps.addend.ptr<cv::Vec3f>(y);
    cv::Vec3b* dst = canvas->ptr<cv::Vec3b>(y);
    for (int x = 0; x < canvas_size_.width; ++x) {
      for (int ch = 0; ch < 3; ++ch) dst[x][ch] = cv::saturate_cast<uchar>(g[x][ch] * m[x] + add[x][ch]);
    }
  }
}

void SynthRenderer::DrawObjects(const SE3& T_w_c, double t, cv::Mat* canvas) const {
  const Mat3 R_c_w = T_w_c.linear().transpose();
  const Vec3 c = T_w_c.translation();
  // Frustum planes through the optical centre (inward normals), canvas edges.
  const double xl = -canvas_.cx / canvas_.fx, xr = (canvas_size_.width - 1 - canvas_.cx) / canvas_.fx;
  const double yt = -canvas_.cy / canvas_.fy, yb = (canvas_size_.height - 1 - canvas_.cy) / canvas_.fy;
  const Vec3 planes[4] = {Vec3(1, 0, -xl).normalized(), Vec3(-1, 0, xr).normalized(), Vec3(0, 1, -yt).normalized(),
                          Vec3(0, -1, yb).normalized()};
  std::vector<std::pair<double, int>> order;
  const auto& objects = scene_->Objects();
  for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
    const Vec3 p = R_c_w * (objects[i].center - c);
    const double r = objects[i].radius;
    if (p.z() + r < kNearPlaneM) continue;
    bool outside = false;
    for (const Vec3& n : planes) outside = outside || n.dot(p) < -r;
    if (!outside) order.emplace_back((objects[i].center - c).norm(), i);
  }
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  const cv::Rect canvas_rect(cv::Point(0, 0), canvas_size_);
  const Mat3 K = canvas_.K();
  const cv::Vec3f horizon = scene_->HorizonColour();
  cv::Mat patch, mask;
  std::vector<ClipVertex> polygon;
  std::vector<Vec2> pixels;
  std::vector<cv::Point> fixed;
  for (const auto& [distance, index] : order) {
    const SceneObject& object = objects[index];
    const double cloud = scene_->CloudShade(object.center.x(), object.center.y(), t);
    for (const SceneFace& face : object.faces) {
      if (face.normal.dot(c - face.origin) <= 0) continue;  // Seen from behind.
      polygon.clear();
      for (const Vec2& q : face.polygon) {
        polygon.push_back({R_c_w * (face.origin + face.u_axis * q.x() + face.v_axis * q.y() - c), q});
      }
      const std::vector<ClipVertex> clipped = ClipNear(polygon);
      if (clipped.size() < 3) continue;
      pixels.clear();
      std::vector<Vec2> face_points;
      double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
      for (const ClipVertex& vtx : clipped) {
        const Vec2 px = canvas_.Project(vtx.p_c);
        pixels.push_back(px);
        face_points.push_back(vtx.q);
        u0 = std::min(u0, px.x()), u1 = std::max(u1, px.x()), v0 = std::min(v0, px.y()), v1 = std::max(v1, px.y());
      }
      const cv::Rect roi = cv::Rect(cv::Point(static_cast<int>(std::floor(u0)) - 1, static_cast<int>(std::floor(v0)) - 1),
                                    cv::Point(static_cast<int>(std::ceil(u1)) + 2, static_cast<int>(std::ceil(v1)) + 2)) &
                           canvas_rect;
      if (roi.width <= 0 || roi.height <= 0) continue;
      const MipTexture& texture = scene_->Textures()[face.texture];
      const double area_px = std::max(PolygonArea(pixels), 1e-6);
      const double area_texels = PolygonArea(face_points) / (texture.texel_m * texture.texel_m);
      const double lam = 0.5 * std::log2(std::max(area_texels / area_px, 1e-12)) + kFaceMipBias;
      const int L = std::clamp(static_cast<int>(std::floor(lam + 0.5)), 0, static_cast<int>(texture.levels.size()) - 1);
      const double texel = texture.texel_m * std::ldexp(1.0, L);
      Mat3 B;
      B.col(0) = face.u_axis * texel;
      B.col(1) = face.v_axis * texel;
      B.col(2) = face.origin - face.u_axis * face.texture_offset.x() - face.v_axis * face.texture_offset.y() - c;
      Mat3 T;
      T << 1, 0, -roi.x, 0, 1, -roi.y, 0, 0, 1;
      const Mat3 H = T * K * R_c_w * B;  // Texel (level L) -> ROI pixel.
      cv::warpPerspective(texture.levels[L], patch, cv::Mat(ToMatx(H)), roi.size(), cv::INTER_LINEAR,
                          cv::BORDER_REFLECT_101);
      mask.create(roi.size(), CV_8U);
      mask.setTo(0);
      fixed.clear();
      for (const Vec2& px : pixels) {
        fixed.emplace_back(static_cast<int>(std::lround((px.x() - roi.x) * (1 << kShift))),
                           static_cast<int>(std::lround((px.y() - roi.y) * (1 << kShift))));
      }
      cv::fillConvexPoly(mask, fixed.data(), static_cast<int>(fixed.size()), cv::Scalar(255), cv::LINE_AA, kShift);
      Vec3 centroid = Vec3::Zero();
      for (const ClipVertex& vtx : clipped) centroid += vtx.p_c;
      centroid /= static_cast<double>(clipped.size());
      const double haze = 1.0 - std::exp(-centroid.norm() / options_.visibility_m);
      BlendPatch(patch, mask, static_cast<float>(face.shade * cloud * (1.0 - haze)), horizon * static_cast<float>(haze),
                 (*canvas)(roi));
    }
  }
}

void SynthRenderer::RenderCanvas(const SE3& T_w_c, double t, cv::Mat* canvas_bgr) const {
  GroundMaps maps;
  ComputeGroundMaps(T_w_c, t, &maps);
  DrawGround(T_w_c, maps, canvas_bgr);
  DrawObjects(T_w_c, t, canvas_bgr);
}

cv::Mat SynthRenderer::Distort(const cv::Mat& canvas) const {
  cv::Mat out;
  cv::remap(canvas, out, distort_map1_, distort_map2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

cv::Mat SynthRenderer::RenderView(const SE3& T_w_c, double t) const {
  cv::Mat canvas;
  RenderCanvas(T_w_c, t, &canvas);
  return Distort(canvas);
}

Mat3 SynthRenderer::GroundHomography(const SE3& T_w_a, const SE3& T_w_b) const {
  // Canvas pixel of camera b -> ground point (x, y, 1) -> canvas pixel of camera a.
  const Vec3 cb = T_w_b.translation(), ca = T_w_a.translation();
  Mat3 M;
  M << -cb.z(), 0, cb.x(), 0, -cb.z(), cb.y(), 0, 0, 1;
  Mat3 P;
  P.col(0) = Vec3::UnitX();
  P.col(1) = Vec3::UnitY();
  P.col(2) = -ca;
  return canvas_.K() * T_w_a.linear().transpose() * P * M * T_w_b.linear() * canvas_.Kinv();
}

int SynthRenderer::SubexposureCount(double t) const {
  const double exposure = options_.exposure_ms * 1e-3;
  if (!options_.blur || exposure <= 0) return 1;
  // Image motion over the exposure at a 3x3 grid of canvas points.
  const SE3 poses[3] = {trajectory_.TruePose(t - 0.5 * exposure), trajectory_.TruePose(t),
                        trajectory_.TruePose(t + 0.5 * exposure)};
  const SE3& mid = poses[1];
  double motion = 0;
  for (const double fu : {0.1, 0.5, 0.9}) {
    for (const double fv : {0.1, 0.5, 0.9}) {
      const Vec3 ray = mid.linear() * canvas_.Unproject(Vec2(fu * canvas_size_.width, fv * canvas_size_.height));
      constexpr double kSkyDepthM = 100.0;  // Depth assumed for rays that miss the ground, m.
      const double depth = ray.z() < -1e-6 ? -mid.translation().z() / ray.z() : kSkyDepthM;
      const Vec3 X = mid.translation() + depth * ray;
      Vec2 px[3];
      for (int k = 0; k < 3; ++k) px[k] = canvas_.Project(poses[k].inverse() * X);
      motion = std::max(motion, (px[1] - px[0]).norm() + (px[2] - px[1]).norm());
    }
  }
  return std::clamp(static_cast<int>(std::ceil(motion / options_.blur_step_px)), 1, options_.max_subexposures);
}

cv::Mat SynthRenderer::RenderFrame(int index, int* subexposures) const {
  const double t = FrameTime(index);
  const int n = SubexposureCount(t);
  if (subexposures != nullptr) *subexposures = n;
  const double exposure = options_.exposure_ms * 1e-3;
  // A black frame is the sensor's read noise alone: no scene to draw.
  const bool black = options_.InBlackout(t);
  // Motion blur: the scene is drawn once at the mid-exposure pose; each
  // sub-exposure view is that canvas moved by the homography the ground plane
  // induces between the two poses (exact for the ground; for objects the
  // parallax of a few cm of travel is far below a pixel).
  const SE3 T_mid = trajectory_.TruePose(t);
  cv::Mat canvas, warped;
  if (!black) RenderCanvas(T_mid, t, &canvas);
  cv::Mat sum(canvas_size_, CV_32FC3, cv::Scalar::all(0));
  if (black) {
    // Left at zero signal.
  } else if (n == 1) {
    canvas.convertTo(sum, CV_32FC3);
  } else {
    for (int k = 0; k < n; ++k) {
      const double tk = t - 0.5 * exposure + exposure * (k + 0.5) / n;
      const Mat3 H = GroundHomography(T_mid, trajectory_.TruePose(tk));
      cv::warpPerspective(canvas, warped, cv::Mat(ToMatx(H)), canvas_size_, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                          cv::BORDER_REPLICATE);
      cv::accumulate(warped, sum);
    }
    sum *= 1.0 / n;
  }
  const cv::Mat image = Distort(sum);
  // Exposure gain, vignetting, read + shot noise (seeded per frame).
  cv::RNG rng(options_.seed * 0x9E3779B97F4A7C15ULL + static_cast<uint64_t>(index) + 1);
  cv::Mat noise(image.size(), CV_32FC3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  const float gain = static_cast<float>(ExposureGain(t));
  const float camera_gain = static_cast<float>(AutoExposureGain(t));
  const float read2 = static_cast<float>(options_.noise_read_dn * options_.noise_read_dn);
  const float shot = static_cast<float>(options_.noise_shot_gain);
  cv::Mat out(image.size(), CV_8UC3);
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3f* src = image.ptr<cv::Vec3f>(y);
    const cv::Vec3f* nz = noise.ptr<cv::Vec3f>(y);
    const float* vig = vignette_.ptr<float>(y);
    cv::Vec3b* dst = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < image.cols; ++x) {
      for (int ch = 0; ch < 3; ++ch) {
        const float signal = src[x][ch] * gain * vig[x];
        dst[x][ch] = cv::saturate_cast<uchar>(
            camera_gain * (signal + std::sqrt(read2 + shot * std::max(signal, 0.0f)) * nz[x][ch]));
      }
    }
  }
  return out;
}

}  // namespace fwslam
