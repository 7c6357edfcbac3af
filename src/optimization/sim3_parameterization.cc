#include "fwslam/optimization/sim3_parameterization.h"

#include <ceres/product_manifold.h>

namespace fwslam {

Sim3Block ToSim3Block(const Sim3& S) {
  const Quat q = Quat(S.rotation()).normalized();
  const Vec3& t = S.translation();
  return {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z(), std::log(S.scale())};
}

Sim3 FromSim3Block(const double* block) {
  const Quat q = Quat(block[3], block[0], block[1], block[2]).normalized();
  return Sim3(q.toRotationMatrix(), Vec3(block[4], block[5], block[6]), std::exp(block[7]));
}

std::unique_ptr<ceres::Manifold> MakeSim3Manifold() {
  using Manifold = ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<4>>;
  return std::make_unique<Manifold>();
}

}  // namespace fwslam
