#pragma once
// Private helpers shared by the problems of the optimization module.

#include <atomic>
#include <sstream>
#include <string>

#include <ceres/iteration_callback.h>
#include <ceres/solver.h>

#include "fwslam/core/error.h"

namespace fwslam {
namespace internal {

/// Stops the solver, keeping the last accepted iterate, once *flag is set
/// (LocalMapping raises it when a new keyframe arrives).
class AbortCallback final : public ceres::IterationCallback {
 public:
  explicit AbortCallback(const std::atomic<bool>* flag) : flag_(flag) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    if (flag_ != nullptr && flag_->load(std::memory_order_relaxed)) {
      aborted_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool Aborted() const { return aborted_; }

 private:
  const std::atomic<bool>* flag_;
  bool aborted_ = false;
};

/// Solver options with logging off; the caller sets the rest.
inline ceres::Solver::Options QuietSolverOptions() {
  ceres::Solver::Options options;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

/// Throws Error("<where>: <what>") built from stream arguments.
template <typename... Parts>
[[noreturn]] void Fail(const std::string& where, const Parts&... parts) {
  std::ostringstream what;
  (what << ... << parts);
  ThrowInputError(where, what.str());
}

}  // namespace internal
}  // namespace fwslam
