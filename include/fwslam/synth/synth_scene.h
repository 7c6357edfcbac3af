#pragma once
// The synthetic outdoor scene: a large procedurally textured ground plane
// (z = 0, ENU) with a mip-map pyramid, plus buildings, poles and trees standing
// on it, all made of planar textured polygons. Built deterministically from
// the options' seed around the trajectory's path.

#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/types.h"
#include "fwslam/synth/synth_options.h"
#include "fwslam/synth/synth_trajectory.h"

namespace fwslam {

/// A texture with its mip-map pyramid (level l has spacing texel_m * 2^l;
/// texel i of level l sits at texel 2^l * i of level 0).
struct MipTexture {
  std::vector<cv::Mat> levels;  ///< CV_8UC3 (BGR).
  double texel_m = 0.05;        ///< Sample spacing of level 0, m.
};

/// A planar convex polygon with its texture mapping. A face point with face
/// coordinates (fu, fv) (m) is origin + u_axis * fu + v_axis * fv and shows
/// the texel ((fu + texture_offset.x) / texel, (fv + texture_offset.y) / texel).
struct SceneFace {
  Vec3 origin = Vec3::Zero();
  Vec3 u_axis = Vec3::UnitX();  ///< Unit vector.
  Vec3 v_axis = Vec3::UnitY();  ///< Unit vector orthogonal to u_axis.
  Vec3 normal = Vec3::UnitZ();  ///< Outward normal (faces seen from behind are culled).
  std::vector<Vec2> polygon;    ///< Vertices in face coordinates, m (convex).
  int texture = 0;              ///< Index into SynthScene::Textures().
  Vec2 texture_offset = Vec2::Zero();  ///< m.
  double shade = 1.0;           ///< Sun-angle brightness factor.
};

/// A convex part (or a few nested parts drawn in order) of one object.
struct SceneObject {
  Vec3 center = Vec3::Zero();   ///< For far-to-near sorting, m.
  double radius = 0.0;          ///< Bounding sphere radius around center, m.
  std::vector<SceneFace> faces; ///< Drawn in order after back-face culling.
};

class SynthScene {
 public:
  SynthScene(const SynthOptions& options, const SynthTrajectory& trajectory);

  const MipTexture& Ground() const { return ground_; }
  /// World (x, y) of the centre of ground texel (0, 0) at level 0, m.
  const Vec2& GroundOrigin() const { return ground_origin_; }
  const std::vector<MipTexture>& Textures() const { return textures_; }
  const std::vector<SceneObject>& Objects() const { return objects_; }

  /// Cloud-shadow brightness factor in (0, 1] on the ground at (x, y) at time t.
  double CloudShade(double x, double y, double t) const;
  bool HasCloudShadows() const { return !clouds_.empty(); }

  /// Colour of the haze / sky at the horizon (BGR, 0..255).
  cv::Vec3f HorizonColour() const { return {205.0f, 195.0f, 185.0f}; }
  /// Sky colour of a world ray direction (BGR, 0..255).
  cv::Vec3f SkyColour(const Vec3& direction_w) const;

 private:
  // `photos` are the decoded --texture images.
  void BuildObjects(const SynthOptions& options, const std::vector<cv::Mat>& photos);
  void BuildGround(const SynthOptions& options, const std::vector<cv::Mat>& photos);
  void BakeShadows(cv::Mat* ground, double texel_m) const;

  MipTexture ground_;
  Vec2 ground_origin_ = Vec2::Zero();
  cv::Size ground_size_;
  std::vector<MipTexture> textures_;
  std::vector<SceneObject> objects_;
  cv::Mat clouds_;               // CV_32F, periodic, values in [0, 1] = shadow strength.
  double cloud_texel_m_ = 1.5;  // Cloud field sample spacing, m (clouds ~50 m across).
  Vec2 wind_mps_ = Vec2::Zero();
};

/// Builds the mip pyramid of a level-0 image (Gaussian pyrDown, so the
/// coarser levels are band-limited and sampling them does not alias).
MipTexture MakeMipTexture(const cv::Mat& level0, double texel_m);

}  // namespace fwslam
