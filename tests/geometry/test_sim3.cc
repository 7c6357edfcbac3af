// Sim3 algebra and the RANSAC Sim(3) solver on synthetic correspondences with
// 40 % gross outliers.

#include <gtest/gtest.h>

#include <random>

#include "fwslam/core/error.h"
#include "fwslam/geometry/sim3.h"
#include "fwslam/geometry/sim3_solver.h"

namespace fwslam {
namespace {

Sim3 ExampleSim3() {
  return Sim3(ExpSO3(Vec3(0.1, -0.2, 0.15)), Vec3(0.4, -0.3, 0.8), 1.35);
}

TEST(Sim3, ComposeInverseAndMapAgree) {
  const Sim3 A = ExampleSim3();
  const Sim3 B(ExpSO3(Vec3(-0.3, 0.05, 0.2)), Vec3(-1.0, 2.0, 0.5), 0.7);
  const Vec3 p(0.3, -1.2, 4.0);
  EXPECT_LT(((A * B) * p - A * (B * p)).norm(), 1e-12);
  EXPECT_LT((A.inverse() * (A * p) - p).norm(), 1e-12);
  EXPECT_NEAR((A * A.inverse()).scale(), 1.0, 1e-12);
  EXPECT_LT(((A * A.inverse()).matrix() - Mat4::Identity()).norm(), 1e-12);
  EXPECT_LT((A.matrix() * p.homogeneous() - (A * p).homogeneous()).norm(), 1e-12);
  const Sim3 C = Sim3::FromMatrix(A.matrix());
  EXPECT_NEAR(C.scale(), A.scale(), 1e-12);
  EXPECT_LT((C.rotation() - A.rotation()).norm(), 1e-12);
}

TEST(Sim3, ToSE3KeepsTheCameraCentreInTargetScale) {
  // A camera pose S_c_w: the centre c_w satisfies S_c_w c_w = 0, and so does the rigid pose.
  const Sim3 S_c_w = ExampleSim3();
  const Vec3 centre = S_c_w.inverse() * Vec3::Zero();
  const SE3 T_c_w = S_c_w.ToSE3();
  EXPECT_LT((T_c_w * centre).norm(), 1e-12);
  EXPECT_LT((T_c_w.rotation() - S_c_w.rotation()).norm(), 1e-12);
  const SE3 T = MakeSE3(Quat(ExpSO3(Vec3(0.2, 0.1, 0.0))), Vec3(1, 2, 3));
  EXPECT_LT((Sim3(T).ToSE3().matrix() - T.matrix()).norm(), 1e-12);
}

struct Scene {
  std::vector<Sim3Correspondence> correspondences;
  std::vector<bool> outlier;
};

/// Points in camera 2 at depth 3-10 m, mapped into camera 1 by S_1_2, both
/// projected with 0.5 px noise; a fraction replaced by unrelated points.
Scene MakeScene(const Sim3& S_1_2, const PinholeIntrinsics& K, int n, double outlier_fraction, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> depth(3.0, 10.0);
  std::normal_distribution<double> pixel_noise(0.0, 0.5);
  auto in_front = [&](double z) { return Vec3(u(rng) * 0.6 * z, u(rng) * 0.4 * z, z); };
  Scene scene;
  const int outliers = static_cast<int>(outlier_fraction * n);
  for (int i = 0; i < n; ++i) {
    Sim3Correspondence c;
    c.p2 = in_front(depth(rng));
    c.p1 = S_1_2 * c.p2;
    const bool outlier = i < outliers;
    // An outlier: camera 1 sees some other point, consistently in its own view.
    if (outlier) c.p1 = in_front(depth(rng) * S_1_2.scale());
    c.pixel1 = K.Project(c.p1) + Vec2(pixel_noise(rng), pixel_noise(rng));
    c.pixel2 = K.Project(c.p2) + Vec2(pixel_noise(rng), pixel_noise(rng));
    scene.correspondences.push_back(c);
    scene.outlier.push_back(outlier);
  }
  return scene;
}

TEST(Sim3Ransac, RecoversAKnownSim3WithFortyPercentOutliers) {
  const PinholeIntrinsics K{500, 500, 320, 180};
  // Camera 2 sits 0.8 m beside camera 1 (in camera-1 units), turned, at another scale.
  const Sim3 truth = ExampleSim3();
  const Scene scene = MakeScene(truth, K, 100, 0.4, 7);
  Sim3RansacOptions options;
  options.seed = 3;
  const Sim3RansacResult result = EstimateSim3Ransac(scene.correspondences, K, K, options);
  ASSERT_TRUE(result.success);
  EXPECT_NEAR(result.S_1_2.scale(), truth.scale(), 0.02 * truth.scale());
  EXPECT_LT(LogSO3(result.S_1_2.rotation().transpose() * truth.rotation()).norm() * kRadToDeg, 0.5);
  EXPECT_LT((result.S_1_2.translation() - truth.translation()).norm(), 0.05);
  int true_inliers = 0;
  int false_inliers = 0;
  for (size_t i = 0; i < scene.outlier.size(); ++i) {
    if (!result.inliers[i]) continue;
    (scene.outlier[i] ? false_inliers : true_inliers)++;
  }
  EXPECT_GE(true_inliers, 55);  // Of 60.
  EXPECT_LE(false_inliers, 2);
  EXPECT_LT(result.iterations, options.max_iterations);  // The adaptive stop worked.

  // The same seed gives the same answer.
  const Sim3RansacResult again = EstimateSim3Ransac(scene.correspondences, K, K, options);
  EXPECT_EQ(again.num_inliers, result.num_inliers);
  EXPECT_EQ(again.S_1_2.matrix(), result.S_1_2.matrix());
}

TEST(Sim3Ransac, FailsOnPureOutliersAndTooFewPoints) {
  const PinholeIntrinsics K{500, 500, 320, 180};
  const Scene scene = MakeScene(ExampleSim3(), K, 60, 1.0, 9);
  EXPECT_FALSE(EstimateSim3Ransac(scene.correspondences, K, K).success);
  const std::vector<Sim3Correspondence> two(scene.correspondences.begin(), scene.correspondences.begin() + 2);
  EXPECT_FALSE(EstimateSim3Ransac(two, K, K).success);
  Sim3RansacOptions bad;
  bad.min_inliers = 2;
  EXPECT_THROW(EstimateSim3Ransac(two, K, K, bad), Error);
}

}  // namespace
}  // namespace fwslam
