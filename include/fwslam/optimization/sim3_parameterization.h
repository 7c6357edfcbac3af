#pragma once
// The Sim(3) parameter block of the loop-closing problems (Sim(3) refinement,
// pose graph), next to pose_parameterization.h's SE(3) block and laid out the
// same way:
//   [qx qy qz qw | tx ty tz | log s]
// the unit quaternion of R in Eigen's coefficient order, the translation, and
// the logarithm of the scale, so the scale stays positive without a bound and
// composing scales is adding. Manifold: EigenQuaternionManifold x R^4 (tangent
// size 7). The cost functions using it are small (one or two blocks), so they
// are differentiated automatically; the helpers below are templates for that.

#include <array>
#include <cmath>
#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/manifold.h>

#include "fwslam/geometry/sim3.h"

namespace fwslam {

constexpr int kSim3BlockSize = 8;
using Sim3Block = std::array<double, kSim3BlockSize>;

Sim3Block ToSim3Block(const Sim3& S);
Sim3 FromSim3Block(const double* block);
inline Sim3 FromSim3Block(const Sim3Block& block) { return FromSim3Block(block.data()); }

/// EigenQuaternionManifold x Euclidean(4).
std::unique_ptr<ceres::Manifold> MakeSim3Manifold();

/// A Sim(3) block seen as typed values (T = double or ceres::Jet).
template <typename T>
struct Sim3View {
  Eigen::Quaternion<T> q;
  Eigen::Matrix<T, 3, 1> t;
  T log_s;

  static Sim3View Read(const T* block) {
    return {Eigen::Quaternion<T>(block[3], block[0], block[1], block[2]),
            Eigen::Matrix<T, 3, 1>(block[4], block[5], block[6]), block[7]};
  }
  static Sim3View From(const Sim3& S) {
    const Quat q(S.rotation());
    return {q.cast<T>(), S.translation().cast<T>(), T(std::log(S.scale()))};
  }
  Eigen::Matrix<T, 3, 1> Apply(const Eigen::Matrix<T, 3, 1>& p) const {
    using std::exp;
    return exp(log_s) * (q * p) + t;
  }
  Sim3View Compose(const Sim3View& other) const {
    using std::exp;
    return {q * other.q, exp(log_s) * (q * other.t) + t, log_s + other.log_s};
  }
  Sim3View Inverse() const {
    using std::exp;
    const Eigen::Quaternion<T> q_inv = q.conjugate();
    return {q_inv, -exp(-log_s) * (q_inv * t), -log_s};
  }
};

}  // namespace fwslam
