#include "fwslam/geometry/two_view_reconstruction.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <random>
#include <sstream>

#include <Eigen/Cholesky>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "fwslam/core/error.h"
#include "fwslam/geometry/two_view_geometry.h"
#include "fwslam/geometry/two_view_models.h"

namespace fwslam {
namespace {

constexpr int kMinimalSampleSize = 8;  // Eight-point algorithm (also plenty for the 4-point homography).
constexpr double kChi2OneDofGate = 3.841;  // 95 % quantile, 1 degree of freedom (two_view_models.cc).

struct ModelFit {
  Mat3 M = Mat3::Zero();
  double score = -1.0;
  std::vector<bool> inliers;
  int NumInliers() const { return static_cast<int>(std::count(inliers.begin(), inliers.end(), true)); }
};

std::vector<int> InlierIndices(const std::vector<bool>& inliers) {
  std::vector<int> indices;
  for (size_t i = 0; i < inliers.size(); ++i) {
    if (inliers[i]) indices.push_back(static_cast<int>(i));
  }
  return indices;
}

// RANSAC over the shared minimal samples, then least-squares refits on the
// inliers while the score improves. `estimate` works on normalized points and
// returns a pixel-space model; `score` rates a pixel-space model.
template <typename Estimate, typename Score>
ModelFit FitModel(const std::vector<std::vector<int>>& samples, Estimate estimate, Score score) {
  ModelFit best;
  for (const std::vector<int>& sample : samples) {
    const Mat3 M = estimate(sample);
    const double s = score(M, nullptr);
    if (s > best.score) {
      best.score = s;
      best.M = M;
    }
  }
  if (best.score < 0.0) return best;
  score(best.M, &best.inliers);
  constexpr int kMaxRefits = 3;
  for (int refit = 0; refit < kMaxRefits; ++refit) {
    const std::vector<int> indices = InlierIndices(best.inliers);
    if (static_cast<int>(indices.size()) < kMinimalSampleSize) break;
    const Mat3 M = estimate(indices);
    std::vector<bool> inliers;
    const double s = score(M, &inliers);
    if (!(s > best.score)) break;
    best.M = M;
    best.score = s;
    best.inliers = std::move(inliers);
  }
  return best;
}

// Sampson distance (pixels) of a correspondence to x2^T F x1 = 0.
double SampsonError(const Mat3& F, const Vec2& x1, const Vec2& x2) {
  const Vec3 Fx1 = F * x1.homogeneous();
  const Vec3 Ftx2 = F.transpose() * x2.homogeneous();
  const double denominator = Fx1.head<2>().squaredNorm() + Ftx2.head<2>().squaredNorm();
  if (!(denominator > 0.0)) return 0.0;
  return x2.homogeneous().dot(Fx1) / std::sqrt(denominator);
}

// `refine(use, &R21, &t21)` is the least-squares motion fit over the used
// correspondences; it replaces the eight-point refits on the inliers.
template <typename Refine>
ModelFit FitEssential(const PinholeIntrinsics& intrinsics, const TwoViewReconstructionOptions& options,
                      const std::vector<Vec2>& x1, const std::vector<Vec2>& x2, Refine refine) {
  // Five-point RANSAC (Nister) in the calibrated camera: E has the 5 degrees
  // of freedom of the motion, where the eight-point F has 7; at the sub-degree
  // parallax of a fast start the extra two let F absorb noise, and its
  // projection onto the essential manifold then fits few of its own inliers.
  cv::Mat points1(static_cast<int>(x1.size()), 2, CV_64F), points2(static_cast<int>(x2.size()), 2, CV_64F);
  for (size_t i = 0; i < x1.size(); ++i) {
    const int r = static_cast<int>(i);
    points1.at<double>(r, 0) = x1[i].x();
    points1.at<double>(r, 1) = x1[i].y();
    points2.at<double>(r, 0) = x2[i].x();
    points2.at<double>(r, 1) = x2[i].y();
  }
  cv::Mat K;
  cv::eigen2cv(intrinsics.K(), K);
  // OpenCV's gate is on the Sampson distance in pixels: the 1-DOF chi-square
  // bound of the fundamental score.
  const double threshold_px = options.sigma_px * std::sqrt(kChi2OneDofGate);
  const cv::Mat E = cv::findEssentialMat(points1, points2, K, cv::RANSAC, options.essential_confidence,
                                         threshold_px, options.essential_max_iterations);
  // Several solutions come stacked as 3k x 3; keep the best scoring one.
  ModelFit best;
  const Mat3 Kinv = intrinsics.Kinv();
  for (int block = 0; block + 3 <= E.rows && E.cols == 3; block += 3) {
    Mat3 E21;
    cv::cv2eigen(cv::Mat(E.rowRange(block, block + 3)), E21);
    const Mat3 F21 = Kinv.transpose() * E21 * Kinv;
    std::vector<bool> inliers;
    const double s = ScoreFundamental(F21, x1, x2, options.sigma_px, &inliers);
    if (s > best.score) {
      best.M = F21;
      best.score = s;
      best.inliers = std::move(inliers);
    }
  }
  if (best.score < 0.0) return best;
  // RANSAC keeps the best minimal sample; refit the motion on its inliers while
  // the score improves (the motion of E is the cheirality winner among its four).
  constexpr int kMaxRefits = 3;
  for (int refit = 0; refit < kMaxRefits; ++refit) {
    cv::Mat mask(static_cast<int>(x1.size()), 1, CV_8U);
    for (size_t i = 0; i < x1.size(); ++i) mask.at<uint8_t>(static_cast<int>(i)) = best.inliers[i] ? 1 : 0;
    cv::Mat E_cv, R_cv, t_cv;
    cv::eigen2cv(Mat3(intrinsics.K().transpose() * best.M * intrinsics.K()), E_cv);
    if (cv::recoverPose(E_cv, points1, points2, K, R_cv, t_cv, mask) <= 0) break;
    Mat3 R21;
    Vec3 t21;
    cv::cv2eigen(R_cv, R21);
    cv::cv2eigen(t_cv, t21);
    refine(best.inliers, &R21, &t21);
    const Mat3 F21 = Kinv.transpose() * Skew(t21) * R21 * Kinv;
    std::vector<bool> inliers;
    const double s = ScoreFundamental(F21, x1, x2, options.sigma_px, &inliers);
    if (!(s > best.score)) break;
    best.M = F21;
    best.score = s;
    best.inliers = std::move(inliers);
  }
  return best;
}

// The (R21, unit t21) motions of a homography's decomposition (up to four).
std::vector<std::pair<Mat3, Vec3>> HomographyMotions(const Mat3& H21, const PinholeIntrinsics& intrinsics) {
  cv::Mat H, K;
  cv::eigen2cv(H21, H);
  cv::eigen2cv(intrinsics.K(), K);
  std::vector<cv::Mat> rotations, translations, normals;
  cv::decomposeHomographyMat(H, K, rotations, translations, normals);
  std::vector<std::pair<Mat3, Vec3>> motions;
  for (size_t h = 0; h < rotations.size(); ++h) {
    Mat3 R;
    Vec3 t;
    cv::cv2eigen(rotations[h], R);
    cv::cv2eigen(translations[h], t);
    // t is t/d; a pure rotation leaves it ~0 and its direction undefined.
    motions.emplace_back(R, t.norm() > 0.0 ? Vec3(t.normalized()) : Vec3::UnitZ());
  }
  return motions;
}

double RotationAngleDeg(const Mat3& R) { return LogSO3(R).norm() * kRadToDeg; }

std::string ModelName(TwoViewReconstruction::Model model) {
  return model == TwoViewReconstruction::Model::kHomography ? "homography" : "fundamental";
}

}  // namespace

void TwoViewReconstructionOptions::Check() const {
  if (ransac_iterations < 1) throw Error("TwoViewReconstructionOptions: ransac_iterations must be >= 1");
  if (!(sigma_px > 0.0)) throw Error("TwoViewReconstructionOptions: sigma_px must be > 0");
  if (!(min_parallax_deg >= 0.0 && min_parallax_deg < 90.0))
    throw Error("TwoViewReconstructionOptions: min_parallax_deg must be in [0, 90)");
  if (min_triangulated < 1) throw Error("TwoViewReconstructionOptions: min_triangulated must be >= 1");
  if (!(min_good_fraction >= 0.0 && min_good_fraction <= 1.0))
    throw Error("TwoViewReconstructionOptions: min_good_fraction must be in [0, 1]");
  if (!(homography_ratio > 0.0 && homography_ratio < 1.0))
    throw Error("TwoViewReconstructionOptions: homography_ratio must be in (0, 1)");
  if (!(max_runner_up_fraction > 0.0 && max_runner_up_fraction <= 1.0))
    throw Error("TwoViewReconstructionOptions: max_runner_up_fraction must be in (0, 1]");
  if (!(max_reprojection_px > 0.0)) throw Error("TwoViewReconstructionOptions: max_reprojection_px must be > 0");
  if (refine_iterations < 0) throw Error("TwoViewReconstructionOptions: refine_iterations must be >= 0");
  if (!(essential_confidence > 0.0 && essential_confidence < 1.0))
    throw Error("TwoViewReconstructionOptions: essential_confidence must be in (0, 1)");
  if (!(max_twin_score_ratio > 0.0)) throw Error("TwoViewReconstructionOptions: max_twin_score_ratio must be > 0");
  if (!(distinct_rotation_deg > 0.0)) throw Error("TwoViewReconstructionOptions: distinct_rotation_deg must be > 0");
  if (!(distinct_translation_deg > 0.0 && distinct_translation_deg <= 90.0))
    throw Error("TwoViewReconstructionOptions: distinct_translation_deg must be in (0, 90]");
  if (essential_max_iterations < 1)
    throw Error("TwoViewReconstructionOptions: essential_max_iterations must be >= 1");
}

SE3 TwoViewReconstruction::Result::T_2_1() const {
  SE3 T = SE3::Identity();
  T.linear() = R21;
  T.translation() = t21;
  return T;
}

struct TwoViewReconstruction::Evaluation {
  int good = 0;
  double parallax_deg = 0.0;  // Median over the good points.
  std::vector<Vec3> points;   // Per correspondence, view-1 frame.
  std::vector<bool> good_flags;
};

TwoViewReconstruction::TwoViewReconstruction(const PinholeIntrinsics& intrinsics,
                                             const TwoViewReconstructionOptions& options)
    : intrinsics_(intrinsics), options_(options) {
  options_.Check();
  if (!(intrinsics.fx > 0.0 && intrinsics.fy > 0.0))
    throw Error("TwoViewReconstruction: focal lengths must be positive");
}

TwoViewReconstruction::Evaluation TwoViewReconstruction::Evaluate(const Mat3& R21, const Vec3& t21,
                                                                  const std::vector<Vec2>& x1,
                                                                  const std::vector<Vec2>& x2,
                                                                  const std::vector<bool>& inliers) const {
  const Mat3 K = intrinsics_.K();
  Eigen::Matrix<double, 3, 4> P1 = Eigen::Matrix<double, 3, 4>::Zero(), P2;
  P1.leftCols<3>() = K;
  P2.leftCols<3>() = K * R21;
  P2.col(3) = K * t21;
  const Vec3 centre2 = -R21.transpose() * t21;  // Camera 2's centre in view-1 coordinates.
  const double max_error2 = std::pow(options_.max_reprojection_px * options_.sigma_px, 2);

  Evaluation e;
  e.points.assign(x1.size(), Vec3::Zero());
  e.good_flags.assign(x1.size(), false);
  std::vector<double> parallaxes;
  for (size_t i = 0; i < x1.size(); ++i) {
    if (!inliers[i]) continue;
    Vec3 p1;
    if (!TriangulateDLT(P1, P2, x1[i], x2[i], &p1) || !p1.allFinite()) continue;
    const Vec3 p2 = R21 * p1 + t21;
    // Cheirality: in front of both cameras.
    if (p1.z() <= 0.0 || p2.z() <= 0.0) continue;
    if ((intrinsics_.Project(p1) - x1[i]).squaredNorm() > max_error2) continue;
    if ((intrinsics_.Project(p2) - x2[i]).squaredNorm() > max_error2) continue;
    const Vec3 ray1 = p1, ray2 = p1 - centre2;
    const double cos_parallax = std::clamp(ray1.dot(ray2) / (ray1.norm() * ray2.norm()), -1.0, 1.0);
    parallaxes.push_back(std::acos(cos_parallax) * kRadToDeg);
    e.points[i] = p1;
    e.good_flags[i] = true;
    ++e.good;
  }
  if (!parallaxes.empty()) {
    auto middle = parallaxes.begin() + static_cast<std::ptrdiff_t>(parallaxes.size() / 2);
    std::nth_element(parallaxes.begin(), middle, parallaxes.end());
    e.parallax_deg = *middle;
  }
  return e;
}

void TwoViewReconstruction::RefinePose(const std::vector<Vec2>& x1, const std::vector<Vec2>& x2,
                                       const std::vector<bool>& use, Mat3* R21, Vec3* t21) const {
  // Levenberg-Marquardt on 5 parameters: a rotation increment R = R0 Exp(w)
  // and a unit translation t = normalize(t0 + B v) with B spanning t0's normal
  // plane; residuals are the Sampson errors of the used correspondences.
  const std::vector<int> indices = InlierIndices(use);
  if (static_cast<int>(indices.size()) < kMinimalSampleSize) return;
  const Mat3 Kinv = intrinsics_.Kinv();
  using Vec5 = Eigen::Matrix<double, 5, 1>;
  auto residuals = [&](const Mat3& R0, const Vec3& t0, const Eigen::Matrix<double, 3, 2>& B, const Vec5& delta) {
    const Mat3 R = R0 * ExpSO3(delta.head<3>());
    const Vec3 t = (t0 + B * delta.tail<2>()).normalized();
    const Mat3 F = Kinv.transpose() * Skew(t) * R * Kinv;
    Eigen::VectorXd r(static_cast<Eigen::Index>(indices.size()));
    for (size_t k = 0; k < indices.size(); ++k) {
      const size_t i = static_cast<size_t>(indices[k]);
      r(static_cast<Eigen::Index>(k)) = SampsonError(F, x1[i], x2[i]);
    }
    return r;
  };
  constexpr double kStep = 1e-7;           // Finite-difference step, radians / unit-vector units.
  constexpr double kInitialDamping = 1e-4;
  double damping = kInitialDamping;
  Mat3 R = *R21;
  Vec3 t = t21->normalized();
  for (int iteration = 0; iteration < options_.refine_iterations; ++iteration) {
    Eigen::Matrix<double, 3, 2> B;
    Vec3 helper = std::abs(t.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    B.col(0) = t.cross(helper).normalized();
    B.col(1) = t.cross(B.col(0)).normalized();
    const Eigen::VectorXd r0 = residuals(R, t, B, Vec5::Zero());
    Eigen::MatrixXd J(r0.size(), 5);
    for (int p = 0; p < 5; ++p) {
      Vec5 delta = Vec5::Zero();
      delta(p) = kStep;
      J.col(p) = (residuals(R, t, B, delta) - r0) / kStep;
    }
    const Eigen::Matrix<double, 5, 5> JtJ = J.transpose() * J;
    const Vec5 Jtr = J.transpose() * r0;
    bool improved = false;
    for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
      Eigen::Matrix<double, 5, 5> A = JtJ;
      A.diagonal() += damping * JtJ.diagonal().cwiseMax(1e-12);
      const Vec5 delta = -A.ldlt().solve(Jtr);
      if (residuals(R, t, B, delta).squaredNorm() < r0.squaredNorm()) {
        R = R * ExpSO3(delta.head<3>());
        t = (t + B * delta.tail<2>()).normalized();
        damping = std::max(damping * 0.1, 1e-12);
        improved = true;
      } else {
        damping *= 10.0;
      }
    }
    if (!improved) break;
  }
  // Re-orthonormalize against drift.
  const Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  *R21 = svd.matrixU() * svd.matrixV().transpose();
  *t21 = t;
}

double TwoViewReconstruction::PlanarTwinScoreRatio(const std::vector<Vec2>& x1, const std::vector<Vec2>& x2,
                                                   const std::vector<bool>& inliers, const Mat3& H21,
                                                   const Mat3& R21, const Vec3& t21) const {
  const Mat3 Kinv = intrinsics_.Kinv();
  auto score = [&](const Mat3& R, const Vec3& t) {
    return ScoreFundamental(Mat3(Kinv.transpose() * Skew(t) * R * Kinv), x1, x2, options_.sigma_px, nullptr);
  };
  // The same essential matrix up to the sign of t is the same motion.
  auto same_motion = [&](const Mat3& R, const Vec3& t) {
    const double line_angle_deg =
        std::acos(std::min(1.0, std::abs(t.normalized().dot(t21.normalized())))) * kRadToDeg;
    return RotationAngleDeg(R.transpose() * R21) <= options_.distinct_rotation_deg &&
           line_angle_deg <= options_.distinct_translation_deg;
  };
  const double own = score(R21, t21);
  if (!(own > 0.0)) return 0.0;
  double ratio = 0.0;
  for (auto [R, t] : HomographyMotions(H21, intrinsics_)) {
    if (same_motion(R, t)) continue;
    RefinePose(x1, x2, inliers, &R, &t);
    if (same_motion(R, t)) continue;  // Refined into ours: no rival.
    ratio = std::max(ratio, score(R, t) / own);
  }
  return ratio;
}

TwoViewReconstruction::Summary TwoViewReconstruction::Reconstruct(const std::vector<cv::KeyPoint>& keypoints1,
                                                                  const std::vector<cv::KeyPoint>& keypoints2,
                                                                  const std::vector<int>& matches12,
                                                                  Result* result) const {
  bool too_few_good = false;
  Summary summary = ReconstructWith(keypoints1, keypoints2, matches12, EpipolarSolver::kEightPoint, result,
                                    &too_few_good);
  if (summary.success || !too_few_good || !options_.essential_fallback) return summary;
  summary = ReconstructWith(keypoints1, keypoints2, matches12, EpipolarSolver::kFivePoint, result, &too_few_good);
  summary.five_point = true;
  summary.message = "five-point fallback: " + summary.message;
  return summary;
}

TwoViewReconstruction::Summary TwoViewReconstruction::ReconstructWith(const std::vector<cv::KeyPoint>& keypoints1,
                                                                      const std::vector<cv::KeyPoint>& keypoints2,
                                                                      const std::vector<int>& matches12,
                                                                      EpipolarSolver solver, Result* result,
                                                                      bool* too_few_good) const {
  *too_few_good = false;
  if (result == nullptr) throw Error("TwoViewReconstruction: null result");
  if (matches12.size() != keypoints1.size())
    throw Error("TwoViewReconstruction: matches12 must hold one entry per keypoint of view 1");
  *result = Result();
  result->points.assign(keypoints1.size(), Vec3::Zero());
  result->triangulated.assign(keypoints1.size(), false);

  Summary summary;
  std::vector<int> match_i1;
  std::vector<Vec2> x1, x2;
  for (size_t i1 = 0; i1 < matches12.size(); ++i1) {
    const int i2 = matches12[i1];
    if (i2 < 0) continue;
    if (i2 >= static_cast<int>(keypoints2.size())) throw Error("TwoViewReconstruction: match index out of range");
    match_i1.push_back(static_cast<int>(i1));
    x1.emplace_back(keypoints1[i1].pt.x, keypoints1[i1].pt.y);
    x2.emplace_back(keypoints2[static_cast<size_t>(i2)].pt.x, keypoints2[static_cast<size_t>(i2)].pt.y);
  }
  summary.num_matches = static_cast<int>(x1.size());
  if (summary.num_matches < std::max(kMinimalSampleSize, options_.min_triangulated)) {
    summary.message = "too few matches: " + std::to_string(summary.num_matches);
    return summary;
  }

  // Shared minimal samples (ORB-SLAM draws one set for both models).
  std::mt19937_64 rng(options_.seed);
  std::vector<std::vector<int>> samples(static_cast<size_t>(options_.ransac_iterations));
  std::vector<int> pool(x1.size());
  for (std::vector<int>& sample : samples) {
    for (size_t i = 0; i < pool.size(); ++i) pool[i] = static_cast<int>(i);
    size_t remaining = pool.size();
    for (int k = 0; k < kMinimalSampleSize; ++k) {
      const size_t pick = static_cast<size_t>(rng() % remaining);  // Portable, unlike std distributions.
      sample.push_back(pool[pick]);
      pool[pick] = pool[--remaining];
    }
  }

  std::vector<Vec2> x1n, x2n;
  Mat3 T1, T2;
  NormalizePoints(x1, &x1n, &T1);
  NormalizePoints(x2, &x2n, &T2);
  const double sigma = options_.sigma_px;
  auto fit_homography = [&]() {
    const Mat3 T2inv = T2.inverse();
    return FitModel(
        samples, [&](const std::vector<int>& idx) { return Mat3(T2inv * HomographyDLT(x1n, x2n, idx) * T1); },
        [&](const Mat3& H, std::vector<bool>* inl) { return ScoreHomography(H, x1, x2, sigma, inl); });
  };
  auto fit_fundamental = [&]() {
    if (solver == EpipolarSolver::kFivePoint) {
      return FitEssential(intrinsics_, options_, x1, x2,
                          [&](const std::vector<bool>& use, Mat3* R21, Vec3* t21) { RefinePose(x1, x2, use, R21, t21); });
    }
    return FitModel(
        samples,
        [&](const std::vector<int>& idx) { return Mat3(T2.transpose() * FundamentalEightPoint(x1n, x2n, idx) * T1); },
        [&](const Mat3& F, std::vector<bool>* inl) { return ScoreFundamental(F, x1, x2, sigma, inl); });
  };
  ModelFit homography, fundamental;
  if (options_.parallel) {
    auto future_h = std::async(std::launch::async, fit_homography);
    fundamental = fit_fundamental();
    homography = future_h.get();
  } else {
    homography = fit_homography();
    fundamental = fit_fundamental();
  }
  summary.score_homography = std::max(0.0, homography.score);
  summary.score_fundamental = std::max(0.0, fundamental.score);
  const double total = summary.score_homography + summary.score_fundamental;
  if (!(total > 0.0)) {
    summary.message = "no model explains the matches";
    return summary;
  }
  summary.ratio_homography = summary.score_homography / total;
  summary.model = summary.ratio_homography > options_.homography_ratio ? Model::kHomography : Model::kFundamental;
  const ModelFit& fit = summary.model == Model::kHomography ? homography : fundamental;
  summary.num_inliers = fit.NumInliers();

  // Motion hypotheses of the selected model.
  std::vector<std::pair<Mat3, Vec3>> hypotheses;
  if (summary.model == Model::kHomography) {
    hypotheses = HomographyMotions(fit.M, intrinsics_);
  } else {
    const Mat3 E = intrinsics_.K().transpose() * fit.M * intrinsics_.K();
    Mat3 Ra, Rb;
    Vec3 t;
    DecomposeEssential(E, &Ra, &Rb, &t);
    hypotheses = {{Ra, t}, {Ra, -t}, {Rb, t}, {Rb, -t}};
  }

  std::vector<Evaluation> evaluations;
  size_t best = 0;
  for (const auto& [R, t] : hypotheses) {
    evaluations.push_back(Evaluate(R, t, x1, x2, fit.inliers));
    if (evaluations.back().good > evaluations[best].good) best = evaluations.size() - 1;
  }
  for (size_t h = 0; h < evaluations.size(); ++h) {
    if (h != best) summary.num_runner_up = std::max(summary.num_runner_up, evaluations[h].good);
  }
  const int min_good = std::max(options_.min_triangulated,
                                static_cast<int>(std::ceil(options_.min_good_fraction * summary.num_inliers)));
  auto refusal = [&](const Evaluation& e) -> std::string {
    std::ostringstream why;
    if (e.good < min_good) {
      *too_few_good = summary.model == Model::kFundamental;
      why << ModelName(summary.model) << ": " << e.good << " good points of " << summary.num_inliers
          << " inliers, need " << min_good;
    } else if (summary.num_runner_up >= options_.max_runner_up_fraction * e.good) {
      why << ModelName(summary.model) << ": ambiguous, runner-up hypothesis has " << summary.num_runner_up
          << " good points against " << e.good;
    } else if (e.parallax_deg < options_.min_parallax_deg) {
      why << ModelName(summary.model) << ": parallax " << e.parallax_deg << " deg below "
          << options_.min_parallax_deg;
    }
    return why.str();
  };
  Evaluation chosen = std::move(evaluations[best]);
  Mat3 R21 = hypotheses[best].first;
  Vec3 t21 = hypotheses[best].second;
  summary.num_triangulated = chosen.good;
  summary.parallax_deg = chosen.parallax_deg;
  summary.message = refusal(chosen);
  if (!summary.message.empty()) return summary;

  // Only the epipolar model is refined: on a plane the Sampson error ignores
  // the planar constraint the homography already fitted on all inliers, and
  // refining it measured worse than the homography's decomposition.
  if (summary.model == Model::kFundamental && options_.refine_iterations > 0) {
    RefinePose(x1, x2, chosen.good_flags, &R21, &t21);
    Evaluation refined = Evaluate(R21, t21, x1, x2, fit.inliers);
    summary.num_triangulated = refined.good;
    summary.parallax_deg = refined.parallax_deg;
    summary.message = refusal(refined);
    if (!summary.message.empty()) return summary;
    chosen = std::move(refined);
  }
  // The five-point RANSAC may have returned the plane's twin (see max_twin_score_ratio).
  if (solver == EpipolarSolver::kFivePoint && summary.model == Model::kFundamental && homography.score > 0.0) {
    summary.twin_score_ratio = PlanarTwinScoreRatio(x1, x2, fit.inliers, homography.M, R21, t21);
    if (summary.twin_score_ratio > options_.max_twin_score_ratio) {
      std::ostringstream why;
      why << "fundamental: ambiguous, the planar twin motion scores " << summary.twin_score_ratio << " of ours";
      summary.message = why.str();
      return summary;
    }
  }

  result->R21 = R21;
  result->t21 = t21;
  for (size_t k = 0; k < match_i1.size(); ++k) {
    if (!chosen.good_flags[k]) continue;
    const size_t i1 = static_cast<size_t>(match_i1[k]);
    result->points[i1] = chosen.points[k];
    result->triangulated[i1] = true;
  }
  summary.success = true;
  std::ostringstream message;
  message << ModelName(summary.model) << " (R_H " << summary.ratio_homography << "): " << summary.num_triangulated
          << " points, parallax " << summary.parallax_deg << " deg";
  summary.message = message.str();
  return summary;
}

}  // namespace fwslam
