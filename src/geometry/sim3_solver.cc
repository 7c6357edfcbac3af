#include "fwslam/geometry/sim3_solver.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {

/// Within the bound in one keyframe: in front of the camera and close to the keypoint.
bool ReprojectsWithin(const PinholeIntrinsics& K, const Vec3& p_c, const Vec2& pixel, double information,
                      double chi2_threshold) {
  if (!(p_c.z() > 0)) return false;
  return information * (K.Project(p_c) - pixel).squaredNorm() < chi2_threshold;
}

/// Umeyama with scaling on the selected correspondences (p2 -> p1); false for a degenerate fit.
bool FitSim3(const std::vector<Sim3Correspondence>& correspondences, const std::vector<size_t>& selected,
             Sim3* S_1_2) {
  Eigen::Matrix3Xd source(3, selected.size());
  Eigen::Matrix3Xd target(3, selected.size());
  for (size_t k = 0; k < selected.size(); ++k) {
    source.col(static_cast<Eigen::Index>(k)) = correspondences[selected[k]].p2;
    target.col(static_cast<Eigen::Index>(k)) = correspondences[selected[k]].p1;
  }
  const Mat4 M = Eigen::umeyama(source, target, true);
  if (!M.allFinite()) return false;
  const double det = M.topLeftCorner<3, 3>().determinant();
  // Collinear samples give a rank-deficient covariance and a zero or
  // meaningless scale; a reflection cannot happen for a true similarity.
  if (!(det > 1e-12)) return false;
  *S_1_2 = Sim3::FromMatrix(M);
  return true;
}

int Count(const std::vector<bool>& flags) { return static_cast<int>(std::count(flags.begin(), flags.end(), true)); }

}  // namespace

void Sim3RansacOptions::Check() const {
  if (max_iterations <= 0) throw Error("Sim3RansacOptions: max_iterations must be > 0");
  if (!(confidence > 0 && confidence < 1)) throw Error("Sim3RansacOptions: confidence must be in (0, 1)");
  if (!(chi2_threshold > 0)) throw Error("Sim3RansacOptions: chi2_threshold must be > 0");
  if (min_inliers < 3) throw Error("Sim3RansacOptions: min_inliers must be >= 3");
}

std::vector<bool> Sim3Inliers(const Sim3& S_1_2, const std::vector<Sim3Correspondence>& correspondences,
                              const PinholeIntrinsics& intrinsics1, const PinholeIntrinsics& intrinsics2,
                              double chi2_threshold) {
  const Sim3 S_2_1 = S_1_2.inverse();
  std::vector<bool> inliers(correspondences.size(), false);
  for (size_t i = 0; i < correspondences.size(); ++i) {
    const Sim3Correspondence& c = correspondences[i];
    inliers[i] = ReprojectsWithin(intrinsics1, S_1_2 * c.p2, c.pixel1, c.information1, chi2_threshold) &&
                 ReprojectsWithin(intrinsics2, S_2_1 * c.p1, c.pixel2, c.information2, chi2_threshold);
  }
  return inliers;
}

Sim3RansacResult EstimateSim3Ransac(const std::vector<Sim3Correspondence>& correspondences,
                                    const PinholeIntrinsics& intrinsics1, const PinholeIntrinsics& intrinsics2,
                                    const Sim3RansacOptions& options) {
  options.Check();
  Sim3RansacResult result;
  result.inliers.assign(correspondences.size(), false);
  const size_t n = correspondences.size();
  if (n < 3) return result;

  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<size_t> pick(0, n - 1);
  int needed = options.max_iterations;
  std::vector<size_t> sample(3);
  for (int iteration = 0; iteration < needed; ++iteration) {
    ++result.iterations;
    sample[0] = pick(rng);
    do sample[1] = pick(rng);
    while (sample[1] == sample[0]);
    do sample[2] = pick(rng);
    while (sample[2] == sample[0] || sample[2] == sample[1]);
    Sim3 model;
    if (!FitSim3(correspondences, sample, &model)) continue;
    std::vector<bool> inliers = Sim3Inliers(model, correspondences, intrinsics1, intrinsics2,
                                            options.chi2_threshold);
    const int count = Count(inliers);
    if (count <= result.num_inliers) continue;
    result.num_inliers = count;
    result.inliers = std::move(inliers);
    result.S_1_2 = model;
    // Samples needed for an all-inlier one with the given confidence at this inlier ratio.
    const double w = static_cast<double>(count) / static_cast<double>(n);
    const double p_good = w * w * w;
    if (p_good >= 1.0) {
      needed = iteration + 1;
    } else {
      const double k = std::log(1.0 - options.confidence) / std::log(1.0 - p_good);
      needed = std::min(options.max_iterations, static_cast<int>(std::ceil(k)));
    }
  }
  if (result.num_inliers < 3) return result;

  // One least-squares fit on all inliers; kept only if it holds at least as many.
  std::vector<size_t> selected;
  for (size_t i = 0; i < n; ++i) {
    if (result.inliers[i]) selected.push_back(i);
  }
  Sim3 refit;
  if (FitSim3(correspondences, selected, &refit)) {
    std::vector<bool> inliers = Sim3Inliers(refit, correspondences, intrinsics1, intrinsics2,
                                            options.chi2_threshold);
    const int count = Count(inliers);
    if (count >= result.num_inliers) {
      result.num_inliers = count;
      result.inliers = std::move(inliers);
      result.S_1_2 = refit;
    }
  }
  result.success = result.num_inliers >= options.min_inliers;
  return result;
}

}  // namespace fwslam
