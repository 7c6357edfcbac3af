#pragma once
// Two-view reconstruction for monocular initialization: relative pose and
// triangulated points from 2D-2D matches, choosing between a homography
// (planar scene) and a fundamental matrix (general scene).

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "fwslam/core/types.h"
#include "fwslam/geometry/camera_model.h"

namespace fwslam {

struct TwoViewReconstructionOptions {
  int ransac_iterations = 200;       ///< Minimal 8-point samples tried per model.
  double sigma_px = 1.0;             ///< Std of a keypoint position, pixels (sets the chi-square gates).
  double min_parallax_deg = 1.0;     ///< Median parallax the triangulated points must reach.
  int min_triangulated = 50;         ///< Fewest good points a reconstruction may have.
  double min_good_fraction = 0.9;    ///< Good points needed, as a fraction of the model's inliers.
  double homography_ratio = 0.45;    ///< R_H = S_H / (S_H + S_F) above this selects the homography.
  /// A hypothesis wins clearly when every other has fewer than this fraction
  /// of its good points (ORB-SLAM's homography rule).
  double max_runner_up_fraction = 0.75;
  /// A near-planar scene (the ground seen from above) at small parallax gives
  /// the five-point essential matrix a twin, the homography's other
  /// decomposition, that fits the matches about as well as the true motion,
  /// both with the points in front; RANSAC may return either. The five-point
  /// model is refused when the twin, refined on the same inliers, scores above
  /// this fraction of the chosen motion's score (near-planar fixtures: 0.92 to
  /// above 1; the 1280x720 flights' true starts: 0.73-0.86).
  double max_twin_score_ratio = 0.9;
  /// A homography motion within these angles of the chosen one (rotation;
  /// translation line, sign free) is the chosen motion, not its twin.
  double distinct_rotation_deg = 1.0;
  double distinct_translation_deg = 15.0;
  double max_reprojection_px = 2.0;  ///< Per view, in units of sigma_px (ORB-SLAM: 4 sigma^2 on the square).
  /// Levenberg-Marquardt steps on (R, t) over the good points' Sampson error
  /// when the fundamental model is chosen (the homography's DLT on all inliers
  /// is already its least-squares fit); 0: off.
  int refine_iterations = 10;
  /// The epipolar model is the eight-point fundamental matrix on the shared
  /// samples. At sub-degree parallax over near-planar ground its projection
  /// onto the essential manifold can fit few of its own inliers; then, with
  /// this on, the matches are reconstructed again with the essential matrix of
  /// the calibrated camera from OpenCV's five-point RANSAC (5 degrees of
  /// freedom, where F has 7), guarded by the planar-twin test below.
  bool essential_fallback = true;
  double essential_confidence = 0.999;  ///< RANSAC success probability of the five-point fit.
  int essential_max_iterations = 1000;  ///< Upper bound on its RANSAC iterations.
  uint64_t seed = 1;                 ///< RANSAC seed: same seed and input, same result.
  bool parallel = true;              ///< Estimate the two models concurrently (std::async).

  void Check() const;
};

class TwoViewReconstruction {
 public:
  enum class Model { kNone, kHomography, kFundamental };

  /// Why a reconstruction succeeded or was refused, and the figures behind it.
  struct Summary {
    bool success = false;
    Model model = Model::kNone;
    std::string message;            ///< One line: the refusal reason, or the chosen model.
    double score_homography = 0.0;  ///< S_H.
    double score_fundamental = 0.0; ///< S_F.
    double ratio_homography = 0.0;  ///< R_H = S_H / (S_H + S_F).
    int num_matches = 0;
    int num_inliers = 0;            ///< Of the selected model.
    int num_triangulated = 0;       ///< Good points of the chosen hypothesis.
    int num_runner_up = 0;          ///< Good points of the best other hypothesis.
    double parallax_deg = 0.0;      ///< Median parallax of the good points.
    double twin_score_ratio = 0.0;  ///< Five-point model: planar twin's score / the chosen motion's.
    bool five_point = false;        ///< The five-point essential fallback made this reconstruction.
  };

  struct Result {
    Mat3 R21 = Mat3::Identity();   ///< p_2 = R21 p_1 + t21.
    Vec3 t21 = Vec3::Zero();       ///< Unit length: the scale is free.
    std::vector<Vec3> points;      ///< Per keypoint of view 1: the point in view-1 coordinates.
    std::vector<bool> triangulated;  ///< Per keypoint of view 1: a good triangulated match.
    SE3 T_2_1() const;
  };

  /// `intrinsics`: the (virtual, undistorted) pinhole camera of both views.
  TwoViewReconstruction(const PinholeIntrinsics& intrinsics, const TwoViewReconstructionOptions& options);

  /// Keypoints are undistorted pixels; matches12[i1] = i2 or -1. Fills `result`
  /// (sized to keypoints1) on success; on refusal returns success = false and
  /// the reason, leaving `result` with no triangulated point.
  Summary Reconstruct(const std::vector<cv::KeyPoint>& keypoints1, const std::vector<cv::KeyPoint>& keypoints2,
                      const std::vector<int>& matches12, Result* result) const;

 private:
  struct Evaluation;
  enum class EpipolarSolver { kEightPoint, kFivePoint };

  /// One reconstruction with the given epipolar solver; `too_few_good` tells
  /// whether the epipolar model was refused for triangulating too few of its
  /// inliers (the case of the five-point fallback).
  Summary ReconstructWith(const std::vector<cv::KeyPoint>& keypoints1, const std::vector<cv::KeyPoint>& keypoints2,
                          const std::vector<int>& matches12, EpipolarSolver solver, Result* result,
                          bool* too_few_good) const;

  Evaluation Evaluate(const Mat3& R21, const Vec3& t21, const std::vector<Vec2>& x1, const std::vector<Vec2>& x2,
                      const std::vector<bool>& inliers) const;
  /// The best score of a motion of homography H21 other than (R21, t21),
  /// refined on `inliers`, as a fraction of the score of (R21, t21).
  double PlanarTwinScoreRatio(const std::vector<Vec2>& x1, const std::vector<Vec2>& x2,
                              const std::vector<bool>& inliers, const Mat3& H21, const Mat3& R21,
                              const Vec3& t21) const;
  void RefinePose(const std::vector<Vec2>& x1, const std::vector<Vec2>& x2, const std::vector<bool>& use,
                  Mat3* R21, Vec3* t21) const;

  PinholeIntrinsics intrinsics_;
  TwoViewReconstructionOptions options_;
};

}  // namespace fwslam
