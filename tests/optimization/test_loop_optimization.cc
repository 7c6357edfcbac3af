// The loop-closing problems: Ceres refinement of a Sim(3) on reprojections,
// and the Sim(3) pose graph pulling a drifted loop back.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fwslam/core/error.h"
#include "fwslam/optimization/pose_graph.h"
#include "fwslam/optimization/sim3_optimization.h"
#include "fwslam/optimization/sim3_parameterization.h"

namespace fwslam {
namespace {

double RotationDeg(const Mat3& a, const Mat3& b) { return LogSO3(a.transpose() * b).norm() * kRadToDeg; }

TEST(Sim3Block, RoundTrips) {
  const Sim3 S(ExpSO3(Vec3(0.3, -0.1, 0.2)), Vec3(1, -2, 3), 0.8);
  const Sim3 back = FromSim3Block(ToSim3Block(S));
  EXPECT_LT((back.matrix() - S.matrix()).norm(), 1e-12);
  // The typed view agrees with Sim3's algebra.
  const Sim3 B(ExpSO3(Vec3(-0.2, 0.4, 0.1)), Vec3(0.5, 0.1, -1), 1.7);
  const Vec3 p(0.2, 0.3, 4.0);
  const Sim3View<double> view = Sim3View<double>::From(S).Compose(Sim3View<double>::From(B).Inverse());
  EXPECT_LT((view.Apply(p) - (S * B.inverse()) * p).norm(), 1e-12);
}

TEST(Sim3Refinement, ImprovesARansacLikeEstimateAndFlagsOutliers) {
  const PinholeIntrinsics K{500, 500, 320, 180};
  const Sim3 truth(ExpSO3(Vec3(0.05, 0.3, -0.1)), Vec3(0.6, 0.1, -0.4), 0.8);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> depth(3.0, 12.0);
  std::normal_distribution<double> noise(0.0, 0.7);
  std::vector<Sim3Correspondence> correspondences;
  std::vector<bool> outlier;
  for (int i = 0; i < 120; ++i) {
    const double z = depth(rng);
    Sim3Correspondence c;
    c.p2 = Vec3(u(rng) * 0.6 * z, u(rng) * 0.35 * z, z);
    const Vec3 p1_true = truth * c.p2;
    c.pixel1 = K.Project(p1_true) + Vec2(noise(rng), noise(rng));
    c.pixel2 = K.Project(c.p2) + Vec2(noise(rng), noise(rng));
    // Each keyframe's own point estimate is off along its viewing ray (depth is the weak coordinate).
    c.p1 = p1_true * (1.0 + 0.03 * u(rng));
    const bool bad = i % 5 == 0;  // 20 % gross outliers: the pixel in keyframe 1 is elsewhere.
    if (bad) c.pixel1 += Vec2(40 * u(rng) + 60, 40 * u(rng) - 60);
    correspondences.push_back(c);
    outlier.push_back(bad);
  }
  const Sim3 start = truth * Sim3(ExpSO3(Vec3(0.02, -0.015, 0.01)), Vec3(0.05, -0.04, 0.03), 1.04);
  const Sim3RefinementResult result = RefineSim3(correspondences, K, K, start);
  EXPECT_LT(result.final_cost, result.initial_cost);
  EXPECT_NEAR(result.S_1_2.scale(), truth.scale(), 0.01 * truth.scale());
  EXPECT_LT(RotationDeg(result.S_1_2.rotation(), truth.rotation()), 0.2);
  EXPECT_LT((result.S_1_2.translation() - truth.translation()).norm(), 0.02);
  int wrong = 0;
  for (size_t i = 0; i < outlier.size(); ++i) wrong += result.inliers[i] == outlier[i] ? 1 : 0;
  EXPECT_LE(wrong, 6);
  EXPECT_EQ(result.num_inliers, static_cast<int>(std::count(result.inliers.begin(), result.inliers.end(), true)));
}

/// A circle of `n` keyframes looking outwards, scale 1 (ground truth S_c_w).
std::vector<Sim3> CirclePoses(int n, double radius) {
  std::vector<Sim3> poses;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    const Mat3 R_w_c = ExpSO3(Vec3(0, 0, a)) * ExpSO3(Vec3(-M_PI / 2, 0, 0));
    const Vec3 c(radius * std::cos(a), radius * std::sin(a), 0);
    poses.push_back(Sim3(R_w_c.transpose(), -(R_w_c.transpose() * c), 1.0));
  }
  return poses;
}

Vec3 Centre(const Sim3& S_c_w) { return S_c_w.inverse() * Vec3::Zero(); }

double RmsCentreError(const std::vector<Sim3>& estimate, const std::vector<Sim3>& truth) {
  double sum = 0;
  for (size_t k = 0; k < truth.size(); ++k) sum += (Centre(estimate[k]) - Centre(truth[k])).squaredNorm();
  return std::sqrt(sum / static_cast<double>(truth.size()));
}

TEST(PoseGraph, PullsADriftedLoopBack) {
  constexpr int kNodes = 60;
  const std::vector<Sim3> truth = CirclePoses(kNodes, 20.0);
  // Odometry as a monocular map makes it: every step slightly rotated, off and rescaled,
  // so the chain drifts in rotation, position and scale.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Sim3> drifted{truth[0]};
  std::vector<PoseGraphEdge> edges;
  for (int k = 1; k < kNodes; ++k) {
    const Sim3 S_prev_k = truth[k - 1] * truth[k].inverse();
    const Sim3 error(ExpSO3(Vec3(n(rng), n(rng), n(rng)) * 0.004 + Vec3(0, 0.003, 0)),
                     Vec3(n(rng), n(rng), n(rng)) * 0.02, std::exp(0.004 + 0.002 * n(rng)));
    const Sim3 measured = S_prev_k * error;
    drifted.push_back(measured.inverse() * drifted.back());
    edges.push_back({k - 1, k, measured, 1.0});
  }
  // Second-neighbour (covisibility-like) edges measured on the drifted chain.
  for (int k = 2; k < kNodes; ++k) edges.push_back({k - 2, k, drifted[k - 2] * drifted[k].inverse(), 1.0});
  // The loop: the last keyframe re-observes the first one, measured without drift.
  edges.push_back({kNodes - 1, 0, truth[kNodes - 1] * truth[0].inverse(), 1.0});

  std::vector<PoseGraphNode> nodes;
  for (int k = 0; k < kNodes; ++k) nodes.push_back({drifted[k], k == 0});
  const double before = RmsCentreError(drifted, truth);
  const PoseGraphResult result = OptimizePoseGraph(nodes, edges);
  const double after = RmsCentreError(result.S_c_w, truth);
  std::printf("pose graph: RMS centre error %.3f m -> %.3f m (%.1fx), end-point %.3f -> %.3f m, %d iterations\n",
              before, after, before / after, (Centre(drifted.back()) - Centre(truth.back())).norm(),
              (Centre(result.S_c_w.back()) - Centre(truth.back())).norm(), result.iterations);
  EXPECT_GT(before, 1.0);          // The drift is real ...
  EXPECT_LT(after, before / 4.0);  // ... and the loop removes most of it.
  EXPECT_LT(result.final_cost, result.initial_cost);
  EXPECT_EQ(result.S_c_w[0].matrix(), truth[0].matrix());  // The fixed node stays.
  EXPECT_NEAR(result.S_c_w.back().scale(), 1.0, 0.05);  // The drifted scale is undone.
}

TEST(PoseGraph, RejectsBadInput) {
  const std::vector<PoseGraphNode> nodes{{Sim3(), false}, {Sim3(), false}};
  EXPECT_THROW(OptimizePoseGraph(nodes, {{0, 1, Sim3(), 1.0}}), Error);  // No gauge.
  const std::vector<PoseGraphNode> fixed{{Sim3(), true}, {Sim3(), false}};
  EXPECT_THROW(OptimizePoseGraph(fixed, {{0, 2, Sim3(), 1.0}}), Error);
  EXPECT_THROW(OptimizePoseGraph(fixed, {{0, 1, Sim3(), 0.0}}), Error);
  EXPECT_NO_THROW(OptimizePoseGraph(fixed, {{0, 1, Sim3(), 1.0}}));
}

}  // namespace
}  // namespace fwslam
