#include <gtest/gtest.h>

#include <optional>
#include <thread>
#include <vector>

#include "../testing/error_message.h"
#include "fwslam/core/error.h"
#include "fwslam/core/one_ahead_stage.h"

namespace fwslam {
namespace {

/// Squares, and throws on 13 (the unlucky item).
int SquareUnless13(int x) {
  if (x == 13) throw Error("item 13 refused");
  return x * x;
}

/// Every output of a stage fed 0..n-1 then flushed, in arrival order, with
/// the push that returned it (-1: the flush).
struct Arrival {
  int output;
  int push;
};
std::vector<Arrival> Feed(OneAheadStage<int, int>& stage, int n) {
  std::vector<Arrival> arrivals;
  for (int i = 0; i < n; ++i) {
    if (std::optional<int> out = stage.Push(i)) arrivals.push_back({*out, i});
  }
  if (std::optional<int> out = stage.Flush()) arrivals.push_back({*out, -1});
  return arrivals;
}

TEST(OneAheadStage, InlineReturnsEachOutputFromItsOwnPush) {
  OneAheadStage<int, int> stage(SquareUnless13, /*threaded=*/false, "test_stage");
  const std::vector<Arrival> arrivals = Feed(stage, 10);
  ASSERT_EQ(arrivals.size(), 10u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(arrivals[static_cast<size_t>(i)].output, i * i);
    EXPECT_EQ(arrivals[static_cast<size_t>(i)].push, i);
  }
}

TEST(OneAheadStage, ThreadedGivesTheSameOutputsOnePushLaterAndFlushesTheLast) {
  OneAheadStage<int, int> stage(SquareUnless13, /*threaded=*/true, "test_stage");
  for (int round = 0; round < 2; ++round) {  // A flushed stage starts over.
    const std::vector<Arrival> arrivals = Feed(stage, 10);
    ASSERT_EQ(arrivals.size(), 10u);
    for (int i = 0; i < 10; ++i) {
      EXPECT_EQ(arrivals[static_cast<size_t>(i)].output, i * i);
      EXPECT_EQ(arrivals[static_cast<size_t>(i)].push, i < 9 ? i + 1 : -1) << "round " << round;
    }
  }
  EXPECT_FALSE(stage.Flush().has_value()) << "nothing left inside";
}

TEST(OneAheadStage, ThreadedRunsTheFunctionInItsWorker) {
  const std::thread::id caller = std::this_thread::get_id();
  OneAheadStage<int, bool> stage([&](int) { return std::this_thread::get_id() != caller; }, /*threaded=*/true,
                                 "test_stage");
  EXPECT_FALSE(stage.Push(0).has_value());
  EXPECT_EQ(stage.Push(1), std::optional<bool>(true));
  EXPECT_EQ(stage.Flush(), std::optional<bool>(true));
}

TEST(OneAheadStage, AnErrorIsRethrownWhereItsOutputWouldHaveArrivedAndTheStageGoesOn) {
  for (const bool threaded : {false, true}) {
    OneAheadStage<int, int> stage(SquareUnless13, threaded, "test_stage");
    for (int i = 10; i < 13; ++i) stage.Push(i);
    // Inline: item 13's own push; threaded: the push after it.
    if (threaded) {
      EXPECT_EQ(stage.Push(13), std::optional<int>(144));
    }
    const int thrower = threaded ? 14 : 13;
    EXPECT_EQ(test::ErrorMessage([&] { stage.Push(thrower); }), "item 13 refused") << "threaded " << threaded;
    // The item pushed with the throwing call is still processed.
    if (threaded) {
      EXPECT_EQ(stage.Push(15), std::optional<int>(196));
      EXPECT_EQ(stage.Flush(), std::optional<int>(225));
    } else {
      EXPECT_EQ(stage.Push(15), std::optional<int>(225));
    }
  }
}

}  // namespace
}  // namespace fwslam
