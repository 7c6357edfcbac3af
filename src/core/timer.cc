#include "fwslam/core/timer.h"

#include <algorithm>
#include <numeric>

namespace fwslam {

void StageTimes::Add(const std::string& stage, double ms) {
  for (auto& entry : entries_) {
    if (entry.first == stage) {
      entry.second += ms;
      return;
    }
  }
  entries_.emplace_back(stage, ms);
}

double StageTimes::Get(const std::string& stage) const {
  for (const auto& entry : entries_) {
    if (entry.first == stage) return entry.second;
  }
  return 0.0;
}

double StageTimes::Total() const {
  double total = 0.0;
  for (const auto& entry : entries_) total += entry.second;
  return total;
}

void StageStatistics::Add(const StageTimes& times) {
  for (const auto& [stage, ms] : times.Entries()) {
    if (!samples_.count(stage)) order_.push_back(stage);
    samples_[stage].push_back(ms);
  }
}

double StageStatistics::Median(const std::string& stage) const {
  const auto it = samples_.find(stage);
  return it == samples_.end() ? 0.0 : fwslam::Median(it->second);
}

double StageStatistics::Mean(const std::string& stage) const {
  const auto it = samples_.find(stage);
  if (it == samples_.end() || it->second.empty()) return 0.0;
  return std::accumulate(it->second.begin(), it->second.end(), 0.0) /
         static_cast<double>(it->second.size());
}

size_t StageStatistics::Count(const std::string& stage) const {
  const auto it = samples_.find(stage);
  return it == samples_.end() ? 0 : it->second.size();
}

std::vector<double> StageStatistics::Samples(const std::string& stage) const {
  const auto it = samples_.find(stage);
  return it == samples_.end() ? std::vector<double>{} : it->second;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<long>(mid), values.end());
  double median = values[mid];
  if (values.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(values.begin(), values.begin() + static_cast<long>(mid)));
  }
  return median;
}

}  // namespace fwslam
