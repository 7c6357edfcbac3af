#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "fwslam/core/error.h"
#include "fwslam/geometry/two_view_models.h"
#include "fwslam/geometry/two_view_reconstruction.h"

namespace fwslam {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Synthetic two-view scene: points in view-1 coordinates, view 2 at T_2_1,
// both projected by one pinhole camera with Gaussian pixel noise.
struct Scene {
  PinholeIntrinsics k{500.0, 500.0, 320.0, 240.0};
  SE3 T_2_1 = SE3::Identity();
  std::vector<Vec3> points;
  std::vector<cv::KeyPoint> keypoints1, keypoints2;
  std::vector<int> matches12;

  void Project(double noise_px, uint64_t seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::normal_distribution<double> noise(0.0, noise_px);
    std::vector<Vec3> visible;
    for (const Vec3& p1 : points) {
      const Vec3 p2 = T_2_1 * p1;
      if (p1.z() <= 0.1 || p2.z() <= 0.1) continue;
      const Vec2 u1 = k.Project(p1), u2 = k.Project(p2);
      if (u1.x() < 0 || u1.x() >= 640 || u1.y() < 0 || u1.y() >= 480) continue;
      if (u2.x() < 0 || u2.x() >= 640 || u2.y() < 0 || u2.y() >= 480) continue;
      keypoints1.emplace_back(cv::Point2f(static_cast<float>(u1.x() + noise(rng)), static_cast<float>(u1.y() + noise(rng))), 31.f);
      keypoints2.emplace_back(cv::Point2f(static_cast<float>(u2.x() + noise(rng)), static_cast<float>(u2.y() + noise(rng))), 31.f);
      visible.push_back(p1);
    }
    points = visible;
    // View 2's keypoints in reversed order so the match indices are not trivial.
    std::reverse(keypoints2.begin(), keypoints2.end());
    matches12.resize(keypoints1.size());
    for (size_t i = 0; i < matches12.size(); ++i) matches12[i] = static_cast<int>(keypoints2.size() - 1 - i);
  }
};

SE3 Motion(double angle_deg, const Vec3& axis, const Vec3& centre2_in_1) {
  // Camera 2 rotated by angle about axis and centred at centre2_in_1 (view-1 frame).
  const Mat3 R_1_2 = Eigen::AngleAxisd(angle_deg * kDeg, axis.normalized()).toRotationMatrix();
  SE3 T_1_2 = SE3::Identity();
  T_1_2.linear() = R_1_2;
  T_1_2.translation() = centre2_in_1;
  return T_1_2.inverse();
}

Scene GeneralScene(const SE3& T_2_1, int count, uint64_t seed, double near = 4.0, double far = 12.0) {
  Scene s;
  s.T_2_1 = T_2_1;
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> u(-1.0, 1.0), depth(near, far);
  for (int i = 0; i < count; ++i) {
    const double z = depth(rng);
    s.points.emplace_back(u(rng) * 0.6 * z, u(rng) * 0.45 * z, z);
  }
  return s;
}

Scene PlanarScene(const SE3& T_2_1, int count, uint64_t seed, double tilt_deg = 30.0) {
  Scene s;
  s.T_2_1 = T_2_1;
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Ground-like plane tilted 30 degrees, 6 m ahead along the axis.
  const Mat3 R_plane = Eigen::AngleAxisd(-tilt_deg * kDeg, Vec3::UnitX()).toRotationMatrix();
  for (int i = 0; i < count; ++i) {
    s.points.push_back(Vec3(0, 0, 6.0) + R_plane * Vec3(u(rng) * 4.0, u(rng) * 3.0, 0.0));
  }
  return s;
}

double RotationErrorDeg(const Mat3& a, const Mat3& b) { return LogSO3(a.transpose() * b).norm() / kDeg; }

double AngleDeg(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

struct Accuracy {
  double rotation_deg, translation_deg, median_point_error, p90_point_error, max_point_error;
  int triangulated;
};

Accuracy Measure(const Scene& s, const TwoViewReconstruction::Result& r) {
  Accuracy a{};
  a.rotation_deg = RotationErrorDeg(r.R21, s.T_2_1.linear());
  a.translation_deg = AngleDeg(r.t21, s.T_2_1.translation());
  // Estimated points have |t| = 1: scale them by the true baseline.
  const double scale = s.T_2_1.translation().norm();
  std::vector<double> errors;
  for (size_t i = 0; i < s.points.size(); ++i) {
    if (!r.triangulated[i]) continue;
    errors.push_back((scale * r.points[i] - s.points[i]).norm() / s.points[i].norm());
  }
  a.triangulated = static_cast<int>(errors.size());
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    a.median_point_error = errors[errors.size() / 2];
    a.p90_point_error = errors[errors.size() * 9 / 10];
    a.max_point_error = errors.back();
  }
  return a;
}

// Reconstruction of the scene's matches with the default options.
TwoViewReconstruction::Summary Reconstruct(const Scene& s, TwoViewReconstruction::Result* result) {
  const TwoViewReconstruction reconstruction(s.k, TwoViewReconstructionOptions());
  return reconstruction.Reconstruct(s.keypoints1, s.keypoints2, s.matches12, result);
}

// Upper bounds on an Accuracy (infinity: not bounded) and the fraction of the
// scene's points that must be triangulated.
struct Bounds {
  double rotation_deg, translation_deg, median_point_error;
  double p90_point_error = kUnbounded, max_point_error = kUnbounded;
  double min_triangulated_fraction = 0.0;
  static constexpr double kUnbounded = std::numeric_limits<double>::infinity();
};

void ExpectWithin(const Accuracy& a, const Bounds& b, size_t points) {
  EXPECT_LT(a.rotation_deg, b.rotation_deg);
  EXPECT_LT(a.translation_deg, b.translation_deg);
  EXPECT_LT(a.median_point_error, b.median_point_error);
  EXPECT_LT(a.p90_point_error, b.p90_point_error);
  EXPECT_LT(a.max_point_error, b.max_point_error);
  EXPECT_GE(a.triangulated, b.min_triangulated_fraction * static_cast<double>(points));
}

void PrintAccuracy(const char* scene, uint64_t seed, const TwoViewReconstruction::Summary& summary,
                   const Accuracy& a, size_t points) {
  std::printf("%s seed %d: %s | R %.4f deg, t %.3f deg, points median %.4f p90 %.4f max %.4f, %d of %zu\n", scene,
              static_cast<int>(seed), summary.message.c_str(), a.rotation_deg, a.translation_deg,
              a.median_point_error, a.p90_point_error, a.max_point_error, a.triangulated, points);
}

// Reconstructs make_scene(seed) for seeds 1-3: each must succeed with `model`
// and stay within `bounds`.
template <typename MakeScene>
void ExpectSeedsWithin(const char* label, MakeScene make_scene, TwoViewReconstruction::Model model,
                       const Bounds& bounds) {
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const Scene s = make_scene(seed);
    TwoViewReconstruction::Result result;
    const auto summary = Reconstruct(s, &result);
    ASSERT_TRUE(summary.success) << summary.message;
    EXPECT_EQ(summary.model, model) << summary.ratio_homography;
    EXPECT_NEAR(result.t21.norm(), 1.0, 1e-12);
    const Accuracy a = Measure(s, result);
    PrintAccuracy(label, seed, summary, a, s.points.size());
    ExpectWithin(a, bounds, s.points.size());
  }
}

// Camera 2 0.7 m to the side of camera 1 and turned 4 degrees; 0.5 px noise.
// Over three seeds the pose must be within 0.1 deg / 1 deg and the points
// within 2 % (median) and 6 % (90th percentile) of their distance, the depth
// error the noise implies at these parallaxes (2-5 deg).
TEST(TwoViewReconstruction, GeneralSceneSelectsTheFundamentalMatrix) {
  Bounds bounds{0.1, 1.0, 0.02};
  bounds.p90_point_error = 0.06;
  bounds.min_triangulated_fraction = 0.9;
  ExpectSeedsWithin("general", [](uint64_t seed) {
    Scene s = GeneralScene(Motion(4.0, Vec3(0.1, 1.0, 0.05), Vec3(0.7, 0.05, 0.3)), 800, seed, 2.0, 20.0);
    s.Project(0.5, seed + 10);
    return s;
  }, TwoViewReconstruction::Model::kFundamental, bounds);
}

// A plane tilted 30 degrees 6 m ahead, camera 2 1 m to the side (so the twin
// homography solution puts many points behind a camera and is rejected).
TEST(TwoViewReconstruction, PlanarSceneSelectsTheHomography) {
  Bounds bounds{0.1, 1.0, 0.015};
  bounds.max_point_error = 0.05;
  bounds.min_triangulated_fraction = 0.9;
  ExpectSeedsWithin("planar", [](uint64_t seed) {
    Scene s = PlanarScene(Motion(3.0, Vec3(0.2, 1.0, 0.0), Vec3(1.0, 0.05, -0.05)), 600, seed);
    s.Project(0.5, seed + 20);
    return s;
  }, TwoViewReconstruction::Model::kHomography, bounds);
}

TEST(TwoViewReconstruction, SurvivesOutliers) {
  Scene s = GeneralScene(Motion(4.0, Vec3(0.1, 1.0, 0.05), Vec3(0.7, 0.05, 0.3)), 800, 7, 2.0, 20.0);
  s.Project(0.5, 8);
  // Every fifth match points at a random wrong keypoint.
  std::mt19937 rng(9);
  std::vector<bool> corrupted(s.matches12.size(), false);
  for (size_t i = 0; i < s.matches12.size(); i += 5) {
    s.matches12[i] = static_cast<int>(rng() % s.keypoints2.size());
    corrupted[i] = true;
  }
  TwoViewReconstruction::Result result;
  const auto summary = Reconstruct(s, &result);
  ASSERT_TRUE(summary.success) << summary.message;
  EXPECT_EQ(summary.model, TwoViewReconstruction::Model::kFundamental);
  for (size_t i = 0; i < corrupted.size(); ++i) {
    if (corrupted[i]) result.triangulated[i] = false;  // Measure only the true matches...
  }
  const Accuracy a = Measure(s, result);
  ExpectWithin(a, Bounds{0.1, 1.0, 0.02}, s.points.size());
  EXPECT_GE(summary.num_inliers, 0.75 * s.points.size());
  EXPECT_LE(summary.num_inliers, 0.85 * s.points.size());
}

// The fast start of a flight over flat ground: a plane seen 60 degrees from
// its normal, camera 2 a few centimetres further along a forward-down path
// and turned 2 degrees (parallax 0.5-2 deg), 150 matches. The epipolar model
// is forced, as Tracking's fallback after an ambiguous homography does. The
// plane's twin motion explains the matches as well as the true one (35-40 deg
// off in translation, 1-4 deg in rotation) and the five-point RANSAC returns
// either: a five-point reconstruction may be refused, but one that is
// accepted must be the true motion.
TEST(TwoViewReconstruction, FivePointFallbackNeverAcceptsThePlanarTwin) {
  TwoViewReconstructionOptions options;
  options.homography_ratio = 0.999999;
  const TwoViewReconstruction reconstruction(Scene().k, options);
  int five_point = 0, accepted = 0, twins_refused = 0;
  for (const double relief : {0.0, 0.03}) {  // Bumps as a fraction of the depth.
    for (const double baseline : {0.1, 0.15, 0.2, 0.3}) {
      for (uint64_t seed = 1; seed <= 10; ++seed) {
        const Vec3 centre(0.3 * baseline, 0.5 * baseline, baseline);
        Scene s = PlanarScene(Motion(2.0, Vec3(1.0, 0.3, 0.1), centre), 150, seed, 60.0);
        std::mt19937 rng(static_cast<unsigned>(seed + 100));
        std::uniform_real_distribution<double> bump(0.0, relief);
        for (Vec3& p : s.points) p.y() -= bump(rng) * p.z();
        s.Project(0.5, seed + 30);
        TwoViewReconstruction::Result result;
        const auto summary = reconstruction.Reconstruct(s.keypoints1, s.keypoints2, s.matches12, &result);
        if (!summary.five_point) continue;
        ++five_point;
        if (summary.message.find("twin") != std::string::npos) ++twins_refused;
        if (!summary.success) continue;
        ++accepted;
        const Accuracy a = Measure(s, result);
        EXPECT_LT(a.rotation_deg, 0.3) << "relief " << relief << " baseline " << baseline << " seed " << seed;
        EXPECT_LT(a.translation_deg, 5.0) << "relief " << relief << " baseline " << baseline << " seed " << seed;
      }
    }
  }
  std::printf("near-planar small baselines: %d of 80 went to the five-point fallback, %d accepted, %d refused as "
              "planar twins\n", five_point, accepted, twins_refused);
  EXPECT_GT(twins_refused, 0);

  // Buildings and trees (40 % of the points up to 30 % nearer than the
  // ground) tell the true motion from the twin: accepted and accurate.
  for (const double baseline : {0.2, 0.3}) {
    for (uint64_t seed = 1; seed <= 10; ++seed) {
      const Vec3 centre(0.3 * baseline, 0.5 * baseline, baseline);
      Scene s = PlanarScene(Motion(1.5, Vec3(1.0, 0.3, 0.1), centre), 150, seed, 60.0);
      std::mt19937 rng(static_cast<unsigned>(seed + 100));
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (Vec3& p : s.points) {
        if (u(rng) < 0.4) p *= 1.0 - 0.3 * u(rng);
      }
      s.Project(0.5, seed + 30);
      TwoViewReconstruction::Result result;
      const auto summary = reconstruction.Reconstruct(s.keypoints1, s.keypoints2, s.matches12, &result);
      ASSERT_TRUE(summary.success) << "baseline " << baseline << " seed " << seed << ": " << summary.message;
      const Accuracy a = Measure(s, result);
      EXPECT_LT(a.rotation_deg, 0.3) << "baseline " << baseline << " seed " << seed;
      EXPECT_LT(a.translation_deg, 5.0) << "baseline " << baseline << " seed " << seed;
    }
  }
}

TEST(TwoViewReconstruction, RefusesPureRotationAndTinyBaselines) {
  for (const double baseline : {0.0, 0.005}) {
    for (const bool planar : {false, true}) {
      const SE3 motion = Motion(5.0, Vec3(0.3, 1.0, 0.1), Vec3(baseline, 0.0, 0.0));
      Scene s = planar ? PlanarScene(motion, 300, 11) : GeneralScene(motion, 300, 11);
      s.Project(0.5, 12);
      TwoViewReconstruction::Result result;
      const auto summary = Reconstruct(s, &result);
      EXPECT_FALSE(summary.success) << "baseline " << baseline << " planar " << planar << ": " << summary.message;
      EXPECT_FALSE(summary.message.empty());
      EXPECT_EQ(std::count(result.triangulated.begin(), result.triangulated.end(), true), 0);
      std::printf("baseline %.3f planar %d refused: %s\n", baseline, planar, summary.message.c_str());
    }
  }
}

TEST(TwoViewReconstruction, RefusesTooFewMatches) {
  Scene s = GeneralScene(Motion(4.0, Vec3(0, 1, 0), Vec3(0.6, 0, 0)), 30, 13);
  s.Project(0.5, 14);
  TwoViewReconstruction::Result result;
  const auto summary = Reconstruct(s, &result);
  EXPECT_FALSE(summary.success);
  EXPECT_EQ(summary.message, "too few matches: " + std::to_string(s.points.size()));
}

TEST(TwoViewReconstruction, DeterministicForASeedWithOrWithoutThreads) {
  Scene s = GeneralScene(Motion(4.0, Vec3(0.1, 1.0, 0.05), Vec3(0.6, 0.05, 0.1)), 400, 15);
  s.Project(0.5, 16);
  TwoViewReconstructionOptions options;
  const TwoViewReconstruction parallel(s.k, options);
  options.parallel = false;
  const TwoViewReconstruction sequential(s.k, options);
  TwoViewReconstruction::Result a, b, c;
  parallel.Reconstruct(s.keypoints1, s.keypoints2, s.matches12, &a);
  parallel.Reconstruct(s.keypoints1, s.keypoints2, s.matches12, &b);
  sequential.Reconstruct(s.keypoints1, s.keypoints2, s.matches12, &c);
  for (const auto* other : {&b, &c}) {
    EXPECT_EQ(other->R21, a.R21);
    EXPECT_EQ(other->t21, a.t21);
    EXPECT_EQ(other->triangulated, a.triangulated);
    for (size_t i = 0; i < a.points.size(); ++i) EXPECT_EQ(other->points[i], a.points[i]);
  }
}

TEST(TwoViewModels, EssentialDecompositionContainsTheTruth) {
  const SE3 T = Motion(10.0, Vec3(1, 2, 3), Vec3(0.3, -0.2, 0.9));
  const Mat3 E = Skew(T.translation()) * T.linear();
  Mat3 Ra, Rb;
  Vec3 t;
  DecomposeEssential(E, &Ra, &Rb, &t);
  const double rotation = std::min(RotationErrorDeg(Ra, T.linear()), RotationErrorDeg(Rb, T.linear()));
  EXPECT_LT(rotation, 1e-9);
  EXPECT_NEAR(std::abs(t.dot(T.translation().normalized())), 1.0, 1e-12);
}

TEST(TwoViewReconstructionOptions, CheckNamesTheBadOption) {
  TwoViewReconstructionOptions options;
  options.homography_ratio = 1.5;
  try {
    options.Check();
    FAIL() << "no throw";
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(), "TwoViewReconstructionOptions: homography_ratio must be in (0, 1)");
  }
}

}  // namespace
}  // namespace fwslam
