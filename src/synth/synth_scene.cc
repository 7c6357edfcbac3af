#include "fwslam/synth/synth_scene.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "synth_random.h"
#include "synth_textures.h"

namespace fwslam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr uint64_t kGroundStream = 201, kObjectStream = 202, kTextureStream = 203, kCloudStream = 204,
                   kClusterStream = 205;
constexpr int kMinMipSize = 8;           // Coarsest mip level keeps at least this many texels per side.
constexpr double kFacadeTexelM = 0.06;   // Sample spacing of the object textures, m.
constexpr double kRoofTexelM = 0.06;
constexpr double kFoliageTexelM = 0.035;
constexpr double kBarkTexelM = 0.02;
constexpr double kPoleTexelM = 0.02;
constexpr int kFacadeVariants = 6, kRoofVariants = 4, kFoliageVariants = 3;
constexpr double kGableFraction = 0.4;     // Share of buildings with a pitched roof.
constexpr double kBuildingsPerCluster = 8.0;  // Mean buildings of a cluster (building_cluster_radius_m > 0).
constexpr double kMarkerClearanceM = 4.0;  // No object within this distance of a test marker, m.
constexpr double kCloudShadowDepth = 0.45;  // Darkest cloud shadow removes this fraction of light.
constexpr int kCloudTexels = 256;          // Period of the cloud field, texels.
const Vec3 kSunDirection = Vec3(0.45, -0.35, 0.82).normalized();  // Towards the sun (SE, ~55 deg up).

double Shade(const Vec3& normal) { return 0.6 + 0.4 * std::max(0.0, normal.dot(kSunDirection)); }

// Index ranges of the texture library, built in this order.
struct TextureIds {
  int facade = 0, roof = 0, foliage = 0, bark = 0, pole = 0, marker = 0;
};

void AddQuadWall(const Vec3& top_left, const Vec3& right, const Vec3& normal, double length, double height,
                 int texture, const Vec2& offset, SceneObject* object) {
  SceneFace face;
  face.origin = top_left;
  face.u_axis = right;
  face.v_axis = -Vec3::UnitZ();
  face.normal = normal;
  face.polygon = {{0, 0}, {length, 0}, {length, height}, {0, height}};
  face.texture = texture;
  face.texture_offset = offset;
  face.shade = Shade(normal);
  object->faces.push_back(face);
}

// A convex planar polygon given counter-clockwise as seen from outside; the
// face frame (and so the texture direction) starts at its first edge.
void AddPolygon(const std::vector<Vec3>& points, int texture, const Vec2& offset, SceneObject* object) {
  SceneFace face;
  face.origin = points[0];
  face.u_axis = (points[1] - points[0]).normalized();
  face.normal = (points[1] - points[0]).cross(points[2] - points[0]).normalized();
  face.v_axis = face.normal.cross(face.u_axis);
  for (const Vec3& p : points) face.polygon.emplace_back((p - face.origin).dot(face.u_axis), (p - face.origin).dot(face.v_axis));
  face.texture = texture;
  face.texture_offset = offset;
  face.shade = Shade(face.normal);
  object->faces.push_back(face);
}

// A tree crown: a regular n-gon frustum widening from r0 (at z0) to r1 (at
// z1), then a straight part up to z2 and a pyramid cap `apex` high.
void AddCrown(const Vec2& c, double r0, double r1, int n, double angle, double z0, double z1, double z2, double apex,
              int texture, SynthRandom* random, SceneObject* object) {
  auto ring = [&](double r, double z) {
    std::vector<Vec3> points(n);
    for (int k = 0; k < n; ++k) {
      const double a = angle + 2 * kPi * k / n;
      points[k] = Vec3(c.x() + r * std::cos(a), c.y() + r * std::sin(a), z);
    }
    return points;
  };
  const std::vector<Vec3> bottom = ring(r0, z0), middle = ring(r1, z1), top = ring(r1, z2);
  const Vec3 tip(c.x(), c.y(), z2 + apex);
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    const Vec2 offset(random->Uniform(0, 8), random->Uniform(0, 8));
    AddPolygon({bottom[k], bottom[k1], middle[k1], middle[k]}, texture, offset, object);
    AddPolygon({middle[k], middle[k1], top[k1], top[k]}, texture, offset, object);
    AddPolygon({top[k], top[k1], tip}, texture, offset, object);
  }
}

// A vertical prism with a regular n-gon (radius r, first vertex at `angle`)
// from z0 to z1, with a flat top (apex == 0) or a pyramid cap `apex` high.
void AddPrism(const Vec2& c, double r, int n, double angle, double z0, double z1, double apex, int side_texture,
              int top_texture, SynthRandom* random, SceneObject* object) {
  std::vector<Vec3> ring(n);
  for (int k = 0; k < n; ++k) {
    const double a = angle + 2 * kPi * k / n;
    ring[k] = Vec3(c.x() + r * std::cos(a), c.y() + r * std::sin(a), z1);
  }
  double u0 = random->Uniform(0, 20);
  const double v0 = random->Uniform(0, 20);
  for (int k = 0; k < n; ++k) {
    const Vec3 edge = ring[(k + 1) % n] - ring[k];
    const double len = edge.norm();
    const Vec3 right = edge / len;
    const Vec3 normal = right.cross(Vec3::UnitZ());  // Outward for a counter-clockwise ring.
    AddQuadWall(ring[k], right, normal, len, z1 - z0, side_texture, Vec2(u0, v0), object);
    u0 += len;
  }
  const Vec2 offset(random->Uniform(0, 20), random->Uniform(0, 20));
  if (apex <= 0) {
    SceneFace top;
    top.origin = Vec3(c.x(), c.y(), z1);
    top.normal = Vec3::UnitZ();
    for (const Vec3& p : ring) top.polygon.emplace_back(p.x() - c.x(), p.y() - c.y());
    top.texture = top_texture;
    top.texture_offset = offset + Vec2(r, r);
    top.shade = Shade(top.normal);
    object->faces.push_back(top);
    return;
  }
  const Vec3 tip(c.x(), c.y(), z1 + apex);
  for (int k = 0; k < n; ++k) {
    const Vec3 e1 = ring[(k + 1) % n] - ring[k];
    const Vec3 e2 = tip - ring[k];
    SceneFace tri;
    tri.origin = ring[k];
    tri.u_axis = e1.normalized();
    tri.v_axis = (e2 - tri.u_axis * tri.u_axis.dot(e2)).normalized();
    tri.normal = tri.u_axis.cross(tri.v_axis);
    tri.polygon = {{0, 0}, {e1.norm(), 0}, {tri.u_axis.dot(e2), tri.v_axis.dot(e2)}};
    tri.texture = top_texture;
    tri.texture_offset = offset;
    tri.shade = Shade(tri.normal);
    object->faces.push_back(tri);
  }
}

void FinishBounds(SceneObject* object) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const SceneFace& f : object->faces) {
    for (const Vec2& q : f.polygon) {
      const Vec3 p = f.origin + f.u_axis * q.x() + f.v_axis * q.y();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  object->center = 0.5 * (lo + hi);
  object->radius = 0.5 * (hi - lo).norm();
}

}  // namespace

MipTexture MakeMipTexture(const cv::Mat& level0, double texel_m) {
  MipTexture texture;
  texture.texel_m = texel_m;
  texture.levels.push_back(level0);
  while (std::min(texture.levels.back().cols, texture.levels.back().rows) >= 2 * kMinMipSize) {
    cv::Mat next;
    cv::pyrDown(texture.levels.back(), next);
    texture.levels.push_back(next);
  }
  return texture;
}

SynthScene::SynthScene(const SynthOptions& options, const SynthTrajectory& trajectory) {
  options.Check();
  // Ground extent: the path's bounding box plus the margin.
  Vec2 lo, hi;
  trajectory.HorizontalBounds(&lo, &hi);
  lo -= Vec2::Constant(options.ground_margin_m);
  hi += Vec2::Constant(options.ground_margin_m);
  ground_origin_ = lo;
  ground_size_ = cv::Size(static_cast<int>(std::ceil((hi.x() - lo.x()) / options.ground_texel_m)) + 1,
                          static_cast<int>(std::ceil((hi.y() - lo.y()) / options.ground_texel_m)) + 1);
  std::vector<cv::Mat> photos;
  for (const std::string& path : options.textures) {
    photos.push_back(cv::imread(path, cv::IMREAD_COLOR));
    if (photos.back().empty()) throw Error("fw_synth options: cannot read texture '" + path + "'");
  }
  // Objects first: their sun shadows are baked into the ground texture.
  BuildObjects(options, photos);
  BuildGround(options, photos);
  if (options.illumination != "none") {
    SynthRandom random(options.seed, kCloudStream);
    // Periodic noise: a tiled random grid resized by an integer factor is periodic.
    constexpr int kGrid = 8;
    cv::Mat grid(kGrid, kGrid, CV_32F);
    for (int y = 0; y < kGrid; ++y)
      for (int x = 0; x < kGrid; ++x) grid.at<float>(y, x) = static_cast<float>(random.Uniform(-1, 1));
    cv::Mat tiled, big;
    cv::repeat(grid, 3, 3, tiled);
    cv::resize(tiled, big, cv::Size(3 * kCloudTexels, 3 * kCloudTexels), 0, 0, cv::INTER_CUBIC);
    const cv::Mat field = big(cv::Rect(kCloudTexels, kCloudTexels, kCloudTexels, kCloudTexels));
    clouds_.create(kCloudTexels, kCloudTexels, CV_32F);
    for (int y = 0; y < kCloudTexels; ++y) {
      for (int x = 0; x < kCloudTexels; ++x) {
        const float v = field.at<float>(y, x);
        const float s = std::clamp((v - 0.1f) / 0.2f, 0.0f, 1.0f);  // soft-edged shadow from noise > 0.1
        clouds_.at<float>(y, x) = static_cast<float>(kCloudShadowDepth) * s * s * (3 - 2 * s);
      }
    }
    const double wind_dir = random.Uniform(0, 2 * kPi), wind_speed = random.Uniform(3.0, 6.0);
    wind_mps_ = wind_speed * Vec2(std::cos(wind_dir), std::sin(wind_dir));
  }
}

void SynthScene::BuildGround(const SynthOptions& options, const std::vector<cv::Mat>& photos) {
  const double texel = options.ground_texel_m;
  const cv::Size size = ground_size_;
  const Vec2 lo = ground_origin_;
  SynthRandom random(options.seed, kGroundStream);
  cv::Mat level0 = MakeGroundTexture(size, texel, photos, &random);
  BakeShadows(&level0, texel);
  for (const SynthMarker& marker : options.markers) {
    if (marker.center_w.z() != 0.0 || marker.normal_w.normalized() != Vec3::UnitZ()) continue;
    constexpr int kShift = 8;
    const double a = (marker.center_w.x() - lo.x()) / texel, b = (marker.center_w.y() - lo.y()) / texel;
    cv::circle(level0, cv::Point(static_cast<int>(std::lround(a * (1 << kShift))),
                                 static_cast<int>(std::lround(b * (1 << kShift)))),
               static_cast<int>(std::lround(marker.radius_m / texel * (1 << kShift))), cv::Scalar(255, 255, 255),
               cv::FILLED, cv::LINE_AA, kShift);
  }
  ground_ = MakeMipTexture(level0, texel);
}

void SynthScene::BakeShadows(cv::Mat* ground, double texel) const {
  // Each object's shadow: the convex hull of its vertices projected along the
  // sun direction onto z = 0, darkened to the ambient share with a soft edge.
  constexpr double kPenumbraTexels = 1.5;  // Gaussian sigma of the shadow edge.
  const double lit = Shade(Vec3::UnitZ()), ambient = Shade(-Vec3::UnitZ());
  const float keep = static_cast<float>(ambient / lit);
  std::vector<cv::Point2f> projected;
  std::vector<cv::Point2f> hull;
  for (const SceneObject& object : objects_) {
    projected.clear();
    for (const SceneFace& f : object.faces) {
      for (const Vec2& q : f.polygon) {
        const Vec3 p = f.origin + f.u_axis * q.x() + f.v_axis * q.y();
        const Vec3 s = p - kSunDirection * (p.z() / kSunDirection.z());
        projected.emplace_back(static_cast<float>((s.x() - ground_origin_.x()) / texel),
                               static_cast<float>((s.y() - ground_origin_.y()) / texel));
      }
    }
    if (object.faces.size() == 1) continue;  // test markers cast none
    cv::convexHull(projected, hull);
    const int pad = static_cast<int>(4 * kPenumbraTexels) + 2;
    const cv::Rect box = (cv::boundingRect(hull) + cv::Size(2 * pad, 2 * pad) - cv::Point(pad, pad)) &
                         cv::Rect(0, 0, ground->cols, ground->rows);
    if (box.empty()) continue;
    cv::Mat mask(box.size(), CV_8U, cv::Scalar(0));
    std::vector<cv::Point> fixed;
    for (const cv::Point2f& p : hull) {
      fixed.emplace_back(static_cast<int>(std::lround((p.x - box.x) * 16)), static_cast<int>(std::lround((p.y - box.y) * 16)));
    }
    cv::fillConvexPoly(mask, fixed.data(), static_cast<int>(fixed.size()), cv::Scalar(255), cv::LINE_AA, 4);
    cv::GaussianBlur(mask, mask, cv::Size(), kPenumbraTexels);
    for (int y = 0; y < box.height; ++y) {
      const uchar* m = mask.ptr<uchar>(y);
      cv::Vec3b* g = ground->ptr<cv::Vec3b>(box.y + y) + box.x;
      for (int x = 0; x < box.width; ++x) {
        if (m[x] == 0) continue;
        const float k = 1.0f - (1.0f - keep) * m[x] * (1.0f / 255.0f);
        for (int c = 0; c < 3; ++c) g[x][c] = cv::saturate_cast<uchar>(g[x][c] * k);
      }
    }
  }
}

void SynthScene::BuildObjects(const SynthOptions& options, const std::vector<cv::Mat>& photos) {
  SynthRandom tex_random(options.seed, kTextureStream);
  TextureIds ids;
  ids.facade = static_cast<int>(textures_.size());
  for (int i = 0; i < kFacadeVariants; ++i) {
    if (!photos.empty() && i % 2 == 1) {
      cv::Mat resized;
      cv::resize(photos[i / 2 % photos.size()], resized, cv::Size(512, 512), 0, 0, cv::INTER_AREA);
      textures_.push_back(MakeMipTexture(resized, kFacadeTexelM));
    } else {
      textures_.push_back(MakeMipTexture(MakeFacadeTexture(kFacadeTexelM, &tex_random), kFacadeTexelM));
    }
  }
  ids.roof = static_cast<int>(textures_.size());
  for (int i = 0; i < kRoofVariants; ++i)
    textures_.push_back(MakeMipTexture(MakeRoofTexture(kRoofTexelM, &tex_random), kRoofTexelM));
  ids.foliage = static_cast<int>(textures_.size());
  for (int i = 0; i < kFoliageVariants; ++i)
    textures_.push_back(MakeMipTexture(MakeFoliageTexture(kFoliageTexelM, &tex_random), kFoliageTexelM));
  ids.bark = static_cast<int>(textures_.size());
  textures_.push_back(MakeMipTexture(MakeBarkTexture(kBarkTexelM, &tex_random), kBarkTexelM));
  ids.pole = static_cast<int>(textures_.size());
  textures_.push_back(MakeMipTexture(MakePoleTexture(kPoleTexelM, &tex_random), kPoleTexelM));
  ids.marker = static_cast<int>(textures_.size());
  textures_.push_back(MakeMipTexture(cv::Mat(16, 16, CV_8UC3, cv::Scalar(255, 255, 255)), 0.05));

  // Objects: rejection sampling over the textured ground, no overlaps.
  SynthRandom random(options.seed, kObjectStream);
  const Vec2 lo = ground_origin_ + Vec2::Constant(5.0);
  const Vec2 hi = ground_origin_ + Vec2(ground_size_.width, ground_size_.height) * options.ground_texel_m -
                  Vec2::Constant(5.0);
  const double area = (hi - lo).prod();
  const double max_height = options.altitude_m - options.altitude_wave_m - options.object_clearance_m;
  constexpr double kCell = 25.0;  // Occupancy grid cell, m (larger than any footprint radius).
  std::map<std::pair<int, int>, std::vector<std::pair<Vec2, double>>> occupied;
  auto fits = [&](const Vec2& c, double r) {
    for (const SynthMarker& marker : options.markers) {
      if ((marker.center_w.head<2>() - c).norm() < r + kMarkerClearanceM) return false;
    }
    const int cx = static_cast<int>(std::floor(c.x() / kCell)), cy = static_cast<int>(std::floor(c.y() / kCell));
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        auto it = occupied.find({cx + dx, cy + dy});
        if (it == occupied.end()) continue;
        for (const auto& [p, pr] : it->second)
          if ((p - c).norm() < r + pr + 1.0) return false;
      }
    occupied[{cx, cy}].push_back({c, r});
    return true;
  };
  const int buildings = static_cast<int>(options.building_density * area / 1000.0);
  const int trees = static_cast<int>(options.tree_density * area / 1000.0);
  const int poles = static_cast<int>(options.pole_density * area / 1000.0);
  // Clustered towns draw their cluster centres from a stream of their own, so
  // the uniform default keeps its random sequence (and its renders).
  std::vector<Vec2> clusters;
  if (options.building_cluster_radius_m > 0) {
    SynthRandom cluster_random(options.seed, kClusterStream);
    const int n = std::max(1, static_cast<int>(std::lround(static_cast<double>(buildings) / kBuildingsPerCluster)));
    for (int k = 0; k < n; ++k)
      clusters.emplace_back(cluster_random.Uniform(lo.x(), hi.x()), cluster_random.Uniform(lo.y(), hi.y()));
  }
  for (int i = 0; i < buildings; ++i) {
    Vec2 c(random.Uniform(lo.x(), hi.x()), random.Uniform(lo.y(), hi.y()));
    if (!clusters.empty()) {
      // The uniform draw picks the cluster and the offset within its disc.
      const Vec2 u = (c - lo).cwiseQuotient(hi - lo);
      const Vec2& centre = clusters[std::min(clusters.size() - 1, static_cast<size_t>(u.x() * clusters.size()))];
      const double a = 2 * kPi * (u.x() * clusters.size() - std::floor(u.x() * clusters.size()));
      c = centre + options.building_cluster_radius_m * std::sqrt(u.y()) * Vec2(std::cos(a), std::sin(a));
    }
    const double w = random.Uniform(6, 22), d = random.Uniform(6, 16);
    const bool gable = random.Uniform() < kGableFraction;
    const double ridge = gable ? random.Uniform(0.2, 0.4) * std::min(w, d) : 0.0;
    const double h = std::min(max_height - ridge,
                              random.Uniform(options.building_height_min_m, options.building_height_max_m));
    const double yaw = random.Uniform(0, kPi);
    const int wall = ids.facade + random.Int(0, kFacadeVariants - 1), roof = ids.roof + random.Int(0, kRoofVariants - 1);
    if (!fits(c, 0.5 * std::hypot(w, d))) continue;
    SceneObject object;
    const Vec3 ax(std::cos(yaw), std::sin(yaw), 0), ay(-std::sin(yaw), std::cos(yaw), 0);
    const Vec3 c3(c.x(), c.y(), 0);
    // Corners counter-clockwise seen from above; each wall's top-left corner seen from outside.
    const Vec3 corners[4] = {c3 - ax * w / 2 - ay * d / 2, c3 + ax * w / 2 - ay * d / 2, c3 + ax * w / 2 + ay * d / 2,
                             c3 - ax * w / 2 + ay * d / 2};
    for (int k = 0; k < 4; ++k) {
      const Vec3 edge = corners[(k + 1) % 4] - corners[k];
      const double len = edge.norm();
      const Vec3 right = edge / len;
      const Vec3 normal = right.cross(Vec3::UnitZ());
      AddQuadWall(corners[k] + Vec3(0, 0, h), right, normal, len, h, wall,
                  Vec2(random.Uniform(0, 12), random.Uniform(0, 3)), &object);
    }
    const Vec3 up(0, 0, h);
    if (gable) {
      // Ridge along the longer side, gable ends in the wall texture.
      const int s0 = w >= d ? 0 : 1;
      Vec3 q[4];
      for (int k = 0; k < 4; ++k) q[k] = corners[(s0 + k) % 4] + up;
      const Vec3 ridge_up(0, 0, ridge);
      const Vec3 r0 = 0.5 * (q[0] + q[3]) + ridge_up, r1 = 0.5 * (q[1] + q[2]) + ridge_up;
      const Vec2 offset(random.Uniform(0, 8), random.Uniform(0, 8));
      AddPolygon({q[0], q[1], r1, r0}, roof, offset, &object);
      AddPolygon({q[2], q[3], r0, r1}, roof, offset, &object);
      AddPolygon({q[3], q[0], r0}, wall, offset, &object);
      AddPolygon({q[1], q[2], r1}, wall, offset, &object);
    } else {
      SceneFace top;
      top.origin = corners[0] + up;
      top.u_axis = ax;
      top.v_axis = ay;
      top.normal = Vec3::UnitZ();
      top.polygon = {{0, 0}, {w, 0}, {w, d}, {0, d}};
      top.texture = roof;
      top.texture_offset = Vec2(random.Uniform(0, 8), random.Uniform(0, 8));
      top.shade = Shade(top.normal);
      object.faces.push_back(top);
    }
    FinishBounds(&object);
    objects_.push_back(object);
  }
  for (int i = 0; i < trees; ++i) {
    const Vec2 c(random.Uniform(lo.x(), hi.x()), random.Uniform(lo.y(), hi.y()));
    const double crown_r = random.Uniform(1.5, 3.5), trunk_h = random.Uniform(1.5, 3.5);
    const double crown_h = std::min(max_height - trunk_h - crown_r, random.Uniform(2.0, 5.0));
    const int foliage = ids.foliage + random.Int(0, kFoliageVariants - 1);
    const double angle = random.Uniform(0, kPi);
    if (crown_h <= 0.5 || !fits(c, crown_r)) continue;
    SceneObject object;
    AddPrism(c, 0.22, 4, angle, 0.0, trunk_h, 0.0, ids.bark, ids.bark, &random, &object);
    AddCrown(c, 0.55 * crown_r, crown_r, 6, angle, trunk_h, trunk_h + 0.35 * crown_h, trunk_h + crown_h, 0.6 * crown_r,
             foliage, &random, &object);
    FinishBounds(&object);
    objects_.push_back(object);
  }
  for (int i = 0; i < poles; ++i) {
    const Vec2 c(random.Uniform(lo.x(), hi.x()), random.Uniform(lo.y(), hi.y()));
    const double h = std::min(max_height, random.Uniform(6, 11));
    if (!fits(c, 0.5)) continue;
    SceneObject object;
    AddPrism(c, 0.18, 4, random.Uniform(0, kPi), 0.0, h, 0.0, ids.pole, ids.pole, &random, &object);
    FinishBounds(&object);
    objects_.push_back(object);
  }
  // Test markers off the ground: flat 24-gons facing their normal.
  for (const SynthMarker& marker : options.markers) {
    const Vec3 n = marker.normal_w.normalized();
    if (marker.center_w.z() == 0.0 && n == Vec3::UnitZ()) continue;
    SceneObject object;
    SceneFace disc;
    disc.origin = marker.center_w;
    disc.normal = n;
    disc.u_axis = (std::abs(n.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX()).cross(n).normalized();
    disc.v_axis = n.cross(disc.u_axis);
    constexpr int kDiscSides = 24;
    for (int k = 0; k < kDiscSides; ++k) {
      const double a = 2 * kPi * k / kDiscSides;
      disc.polygon.emplace_back(marker.radius_m * std::cos(a), marker.radius_m * std::sin(a));
    }
    disc.texture = ids.marker;
    disc.shade = 1.0;
    object.faces.push_back(disc);
    FinishBounds(&object);
    objects_.push_back(object);
  }
}

double SynthScene::CloudShade(double x, double y, double t) const {
  if (clouds_.empty()) return 1.0;
  double u = (x - wind_mps_.x() * t) / cloud_texel_m_, v = (y - wind_mps_.y() * t) / cloud_texel_m_;
  u -= std::floor(u / kCloudTexels) * kCloudTexels;
  v -= std::floor(v / kCloudTexels) * kCloudTexels;
  const int x0 = static_cast<int>(u) % kCloudTexels, y0 = static_cast<int>(v) % kCloudTexels;
  const int x1 = (x0 + 1) % kCloudTexels, y1 = (y0 + 1) % kCloudTexels;
  const double fx = u - std::floor(u), fy = v - std::floor(v);
  const double s = (1 - fy) * ((1 - fx) * clouds_.at<float>(y0, x0) + fx * clouds_.at<float>(y0, x1)) +
                   fy * ((1 - fx) * clouds_.at<float>(y1, x0) + fx * clouds_.at<float>(y1, x1));
  return 1.0 - s;
}

cv::Vec3f SynthScene::SkyColour(const Vec3& direction_w) const {
  const double elevation = std::asin(std::clamp(direction_w.normalized().z(), -1.0, 1.0));
  const float k = static_cast<float>(std::sqrt(std::clamp(elevation / (0.5 * kPi), 0.0, 1.0)));
  const cv::Vec3f zenith(225.0f, 165.0f, 115.0f);
  return (1.0f - k) * HorizonColour() + k * zenith;
}

}  // namespace fwslam
