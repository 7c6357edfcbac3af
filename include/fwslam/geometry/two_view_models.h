#pragma once
// Estimation and scoring of the two-view models of monocular initialization:
// the homography H21 (x2 ~ H21 x1, a planar or purely rotating scene) and the
// fundamental matrix F21 (x2^T F21 x1 = 0, a general scene).

#include <vector>

#include "fwslam/core/types.h"

namespace fwslam {

/// Hartley's normalization: translates the points' centroid to the origin and
/// scales their mean distance from it to sqrt(2). normalized_i = T * point_i.
void NormalizePoints(const std::vector<Vec2>& points, std::vector<Vec2>* normalized, Mat3* T);

/// Direct linear transform from >= 4 correspondences `indices` of x1, x2
/// (already normalized): the H with x2 ~ H x1 minimizing the algebraic error.
Mat3 HomographyDLT(const std::vector<Vec2>& x1, const std::vector<Vec2>& x2, const std::vector<int>& indices);

/// Eight-point algorithm on >= 8 correspondences (already normalized), with
/// the rank-2 constraint enforced: x2^T F x1 = 0.
Mat3 FundamentalEightPoint(const std::vector<Vec2>& x1, const std::vector<Vec2>& x2,
                           const std::vector<int>& indices);

/// Model score in pixels: every correspondence whose error is under the
/// chi-square bound in a direction adds (score_bound - chi2) for it, with
/// chi2 = error^2 / sigma^2. Homography: transfer error 1->2 and 2->1, bound
/// chi2(2 DOF, 95 %) = 5.991. Fundamental: distance to the epipolar line in each
/// image, bound chi2(1 DOF, 95 %) = 3.841, scored against 5.991 like the
/// homography so the two scores compare. `inliers` (optional) receives, per
/// correspondence, whether both directions are under the bound.
double ScoreHomography(const Mat3& H21, const std::vector<Vec2>& x1, const std::vector<Vec2>& x2,
                       double sigma_px, std::vector<bool>* inliers);
double ScoreFundamental(const Mat3& F21, const std::vector<Vec2>& x1, const std::vector<Vec2>& x2,
                        double sigma_px, std::vector<bool>* inliers);

/// The four (R21, t21) factorizations of an essential matrix E21 = [t]x R:
/// rotations Ra, Rb (det +1) and a unit t; the candidates are (Ra, +-t), (Rb, +-t).
void DecomposeEssential(const Mat3& E21, Mat3* Ra, Mat3* Rb, Vec3* t);

}  // namespace fwslam
