#include <gtest/gtest.h>

#include "fwslam/core/timer.h"

namespace fwslam {
namespace {

TEST(StageStatistics, MedianAndMeanPerStage) {
  StageStatistics statistics;
  for (double ms : {1.0, 3.0, 2.0, 10.0}) {
    StageTimes times;
    times.Add("flow", ms);
    times.Add("remap", 2 * ms);
    statistics.Add(times);
  }
  EXPECT_EQ(statistics.Stages(), (std::vector<std::string>{"flow", "remap"}));
  EXPECT_DOUBLE_EQ(statistics.Median("flow"), 2.5);
  EXPECT_DOUBLE_EQ(statistics.Mean("remap"), 8.0);
  EXPECT_EQ(statistics.Count("flow"), 4u);
  EXPECT_DOUBLE_EQ(Median({5.0, 1.0, 3.0}), 3.0);
}

}  // namespace
}  // namespace fwslam
