#include "fwslam/optimization/pose_graph.h"

#include <cmath>
#include <memory>

#include <ceres/autodiff_cost_function.h>
#include <ceres/problem.h>

#include "ceres_support.h"
#include "fwslam/core/timer.h"
#include "fwslam/optimization/sim3_parameterization.h"

namespace fwslam {
namespace {

constexpr const char* kWhere = "OptimizePoseGraph";

struct RelativeSim3Cost {
  Sim3View<double> measured_inverse;  ///< S_i_j_measured^-1.
  double sqrt_weight;

  template <typename T>
  bool operator()(const T* block_i, const T* block_j, T* residual) const {
    const Sim3View<T> S_i = Sim3View<T>::Read(block_i);
    const Sim3View<T> S_j = Sim3View<T>::Read(block_j);
    const Sim3View<T> measured{measured_inverse.q.cast<T>(), measured_inverse.t.cast<T>(),
                               T(measured_inverse.log_s)};
    const Sim3View<T> E = measured.Compose(S_i.Compose(S_j.Inverse()));
    // q and -q are the same rotation: take the one near the identity.
    const T sign = E.q.w() < T(0) ? T(-2) : T(2);
    const T w = T(sqrt_weight);
    residual[0] = w * sign * E.q.x();
    residual[1] = w * sign * E.q.y();
    residual[2] = w * sign * E.q.z();
    residual[3] = w * E.t.x();
    residual[4] = w * E.t.y();
    residual[5] = w * E.t.z();
    residual[6] = w * E.log_s;
    return true;
  }
};

}  // namespace

void PoseGraphOptions::Check() const {
  if (max_iterations < 1) internal::Fail(kWhere, "max_iterations must be >= 1");
  if (num_threads < 1) internal::Fail(kWhere, "num_threads must be >= 1");
}

PoseGraphResult OptimizePoseGraph(const std::vector<PoseGraphNode>& nodes, const std::vector<PoseGraphEdge>& edges,
                                  const PoseGraphOptions& options) {
  options.Check();
  Timer timer;
  bool any_fixed = false;
  std::vector<Sim3Block> blocks;
  blocks.reserve(nodes.size());
  for (size_t n = 0; n < nodes.size(); ++n) {
    const Sim3& S = nodes[n].S_c_w;
    if (!S.matrix().allFinite() || !(S.scale() > 0)) internal::Fail(kWhere, "node ", n, " is not a valid Sim3");
    any_fixed = any_fixed || nodes[n].fixed;
    blocks.push_back(ToSim3Block(S));
  }
  PoseGraphResult result;
  for (const PoseGraphNode& node : nodes) result.S_c_w.push_back(node.S_c_w);
  if (nodes.empty()) return result;
  if (!any_fixed) internal::Fail(kWhere, "no fixed node (the gauge)");

  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  const std::unique_ptr<ceres::Manifold> manifold = MakeSim3Manifold();
  const int num_nodes = static_cast<int>(nodes.size());
  for (size_t e = 0; e < edges.size(); ++e) {
    const PoseGraphEdge& edge = edges[e];
    if (edge.i < 0 || edge.j < 0 || edge.i >= num_nodes || edge.j >= num_nodes || edge.i == edge.j) {
      internal::Fail(kWhere, "edge ", e, " joins nodes ", edge.i, " and ", edge.j, " of ", num_nodes);
    }
    if (!(edge.weight > 0) || !std::isfinite(edge.weight) || !(edge.S_i_j.scale() > 0) ||
        !edge.S_i_j.matrix().allFinite()) {
      internal::Fail(kWhere, "edge ", e, " has weight ", edge.weight, " or an invalid Sim3");
    }
    auto* cost = new ceres::AutoDiffCostFunction<RelativeSim3Cost, 7, kSim3BlockSize, kSim3BlockSize>(
        new RelativeSim3Cost{Sim3View<double>::From(edge.S_i_j.inverse()), std::sqrt(edge.weight)});
    problem.AddResidualBlock(cost, nullptr, blocks[static_cast<size_t>(edge.i)].data(),
                             blocks[static_cast<size_t>(edge.j)].data());
  }
  for (size_t n = 0; n < nodes.size(); ++n) {
    if (!problem.HasParameterBlock(blocks[n].data())) continue;  // No edge: stays as it is.
    problem.SetManifold(blocks[n].data(), manifold.get());
    if (nodes[n].fixed) problem.SetParameterBlockConstant(blocks[n].data());
  }
  if (problem.NumResidualBlocks() == 0) return result;

  ceres::Solver::Options solver = internal::QuietSolverOptions();
  solver.max_num_iterations = options.max_iterations;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.num_threads = options.num_threads;
  internal::AbortCallback abort(options.abort);
  if (options.abort) solver.callbacks.push_back(&abort);
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;
  result.iterations = static_cast<int>(summary.iterations.size());
  for (size_t n = 0; n < nodes.size(); ++n) {
    if (!nodes[n].fixed) result.S_c_w[n] = FromSim3Block(blocks[n]);
  }
  result.solve_ms = timer.ElapsedMs();
  return result;
}

}  // namespace fwslam
