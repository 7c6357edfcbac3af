#pragma once
// What an Options struct reports when its values are inconsistent: one
// problem per offending option, named by its settings-file key (e.g.
// "LoopClosing.minMapKeyFrames"), so that both its Check() and the settings
// loader (config/settings.h), which lists every bad key of a file in one
// error, word it the same way. Header-only: the structs that use it live in
// modules that only link core.

#include <sstream>
#include <string>
#include <vector>

#include "fwslam/core/error.h"

namespace fwslam {

struct OptionProblem {
  std::string key;      ///< The settings key of the option, e.g. "Tracking.refRatio".
  std::string problem;  ///< What is wrong, completing "<key> ...": "must be in (0, 1]".
};
using OptionProblems = std::vector<OptionProblem>;

/// "<key> <problem>; <key> <problem>" (empty when there is none).
inline std::string JoinProblems(const OptionProblems& problems) {
  std::string text;
  for (const OptionProblem& p : problems) text += (text.empty() ? "" : "; ") + p.key + " " + p.problem;
  return text;
}

/// Throws Error(JoinProblems(problems)) unless there are none: what every Check() does.
inline void ThrowIfProblems(const OptionProblems& problems) {
  if (!problems.empty()) throw Error(JoinProblems(problems));
}

/// A number as the messages show it (ostream's default format: 1e+06, 0.25).
inline std::string OptionNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

/// Collects the problems of one Options struct; each Require* adds one when
/// its condition fails.
class OptionChecker {
 public:
  /// Any condition, with its own wording.
  void Require(bool ok, const std::string& key, const std::string& problem) {
    if (!ok) problems_.push_back({key, problem});
  }
  /// min <= value <= max.
  void RequireIn(double value, double min, double max, const std::string& key) {
    Require(value >= min && value <= max, key,
            "must be in [" + OptionNumber(min) + ", " + OptionNumber(max) + "]");
  }
  /// value >= min.
  void RequireAtLeast(double value, double min, const std::string& key) {
    Require(value >= min, key, "must be >= " + OptionNumber(min));
  }
  /// value > 0.
  void RequirePositive(double value, const std::string& key) { Require(value > 0, key, "must be > 0"); }
  /// 0 < value <= 1 (ratios and probabilities).
  void RequireRatio(double value, const std::string& key) {
    Require(value > 0 && value <= 1, key, "must be in (0, 1]");
  }

  const OptionProblems& Problems() const { return problems_; }

 private:
  OptionProblems problems_;
};

}  // namespace fwslam
