// EpipolarSegmentOfRay: where a point on a view-1 ray can appear in view 2
// while in front of both cameras, checked against points sampled along the
// ray from almost zero to almost infinite depth.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "fwslam/geometry/two_view_geometry.h"

namespace fwslam {
namespace {

const PinholeIntrinsics kCamera{700.0, 690.0, 640.0, 360.0};

SE3 Pose(const Vec3& rotation, const Vec3& translation) {
  SE3 T = SE3::Identity();
  T.linear() = ExpSO3(rotation);
  T.translation() = translation;
  return T;
}

/// Pixel coordinates along `axis` of the ray's points in front of view 2, at
/// depths from 1e-6 to 1e8 (log-spaced) and closing in on the depth where the
/// ray crosses view 2's image plane, if it does.
std::vector<double> SampledCoordinates(const Vec3& ray_1, const SE3& T_2_1, int axis) {
  std::vector<double> depths;
  for (double exponent = -6.0; exponent <= 8.0; exponent += 0.001) depths.push_back(std::pow(10.0, exponent));
  const double d_z = (T_2_1.linear() * ray_1).z(), c_z = T_2_1.translation().z();
  if (d_z != 0 && -c_z / d_z > 0) {
    for (double offset = 1e-3; offset > 1e-10; offset /= 10) {
      depths.push_back(-c_z / d_z * (1 + offset));
      depths.push_back(-c_z / d_z * (1 - offset));
    }
  }
  std::vector<double> coordinates;
  for (double depth : depths) {
    const Vec3 p_2 = T_2_1 * (depth * ray_1);
    if (p_2.z() > 0) coordinates.push_back(kCamera.Project(p_2)[axis]);
  }
  return coordinates;
}

TEST(EpipolarSegment, BoundsEverySampledPointInFrontAndIsTight) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int bounded_ends = 0, unbounded_ends = 0, empty = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Small rotations, and large ones that can turn view 2 away from the ray.
    const double turn = trial % 2 == 0 ? 0.4 : 2.5;
    const SE3 T_2_1 = Pose(turn * Vec3(unit(rng), unit(rng), unit(rng)), Vec3(unit(rng), unit(rng), unit(rng)));
    const Vec3 ray_1 = kCamera.Unproject(Vec2(640 + 600 * unit(rng), 360 + 340 * unit(rng))) * (1.0 + unit(rng) * 0.5);
    for (int axis = 0; axis < 2; ++axis) {
      const EpipolarSegment segment = EpipolarSegmentOfRay(ray_1, T_2_1, kCamera, axis);
      const std::vector<double> sampled = SampledCoordinates(ray_1, T_2_1, axis);
      if (segment.empty) {
        ++empty;
        EXPECT_TRUE(sampled.empty()) << "trial " << trial << ": points in front of view 2 but an empty segment";
        continue;
      }
      ASSERT_FALSE(sampled.empty()) << "trial " << trial;
      double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
      for (double u : sampled) {
        EXPECT_GE(u, segment.lo - 1e-6 * (1.0 + std::abs(u))) << "trial " << trial;
        EXPECT_LE(u, segment.hi + 1e-6 * (1.0 + std::abs(u))) << "trial " << trial;
        lowest = std::min(lowest, u);
        highest = std::max(highest, u);
      }
      // Tight: a finite end is reached by the samples (within a pixel), an
      // infinite one is approached far beyond any image.
      for (const auto& [bound, reached] : {std::pair{segment.lo, lowest}, std::pair{segment.hi, highest}}) {
        if (std::isinf(bound)) {
          ++unbounded_ends;
          EXPECT_GT(std::abs(reached), 1e4) << "trial " << trial;
        } else {
          ++bounded_ends;
          EXPECT_NEAR(reached, bound, 1.0 + 1e-3 * std::abs(bound)) << "trial " << trial;
        }
      }
    }
  }
  // The random poses cover every case.
  EXPECT_GT(bounded_ends, 100);
  EXPECT_GT(unbounded_ends, 20);
  EXPECT_GT(empty, 5);
}

TEST(EpipolarSegment, ForwardMotionRunsFromTheEpipoleToTheVanishingPoint) {
  // View 2 one metre behind view 1 on its optical axis, same orientation:
  // the epipole is the principal point, the vanishing point is the pixel itself.
  const SE3 T_2_1 = Pose(Vec3::Zero(), Vec3(0, 0, 1.0));
  const Vec2 pixel(900.0, 500.0);
  const EpipolarSegment x = EpipolarSegmentOfRay(kCamera.Unproject(pixel), T_2_1, kCamera, 0);
  ASSERT_FALSE(x.empty);
  EXPECT_NEAR(x.lo, kCamera.cx, 1e-9);
  EXPECT_NEAR(x.hi, pixel.x(), 1e-9);
  const EpipolarSegment y = EpipolarSegmentOfRay(kCamera.Unproject(pixel), T_2_1, kCamera, 1);
  EXPECT_NEAR(y.lo, kCamera.cy, 1e-9);
  EXPECT_NEAR(y.hi, pixel.y(), 1e-9);
}

TEST(EpipolarSegment, ARayBehindTheSecondCameraHasNoSegment) {
  // View 2 looks back at view 1 from 1 m ahead: the ray of the principal
  // point runs away from it, always behind it.
  const SE3 T_2_1 = Pose(Vec3(0, M_PI, 0), Vec3(0, 0, -1.0));
  const Vec3 behind = T_2_1 * Vec3(0, 0, 5.0);
  ASSERT_LT(behind.z(), 0);
  EXPECT_TRUE(EpipolarSegmentOfRay(Vec3(0, 0, 1), T_2_1, kCamera, 0).empty);
}

}  // namespace
}  // namespace fwslam
