#pragma once
// The one timing facility: a steady-clock stopwatch and a named-stage record
// that feeds stats.json and the benchmarks. No #ifdef timing blocks elsewhere.

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace fwslam {

class Timer {
 public:
  Timer() : start_(Clock::now()) {}
  void Restart() { start_ = Clock::now(); }
  /// Milliseconds since construction or the last Restart().
  double ElapsedMs() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

/// Per-frame times of named stages, in milliseconds, in insertion order.
class StageTimes {
 public:
  void Add(const std::string& stage, double ms);
  /// 0 when the stage was not recorded.
  double Get(const std::string& stage) const;
  double Total() const;
  const std::vector<std::pair<std::string, double>>& Entries() const { return entries_; }

 private:
  std::vector<std::pair<std::string, double>> entries_;
};

/// Accumulates StageTimes over many frames for summaries (median, mean).
class StageStatistics {
 public:
  void Add(const StageTimes& times);
  std::vector<std::string> Stages() const { return order_; }
  double Median(const std::string& stage) const;
  double Mean(const std::string& stage) const;
  size_t Count(const std::string& stage) const;
  /// Every sample of `stage` in the order added (empty when never recorded).
  std::vector<double> Samples(const std::string& stage) const;

 private:
  std::vector<std::string> order_;
  std::map<std::string, std::vector<double>> samples_;
};

/// Median of a sample (0 for an empty one); the argument is taken by value.
double Median(std::vector<double> values);

}  // namespace fwslam
