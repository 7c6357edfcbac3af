#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "fwslam/core/realtime_pacer.h"
#include "fwslam/core/timer.h"

namespace fwslam {
namespace {

TEST(RealtimePacer, WaitsForEachFrameAndMeasuresHowLateABusyCallerIs) {
  RealtimePacer pacer;
  const Timer clock;
  EXPECT_EQ(pacer.WaitFor(100.0), 0.0) << "the first frame starts the clock";
  EXPECT_EQ(pacer.WaitFor(100.05), 0.0);
  EXPECT_GE(clock.ElapsedMs(), 50.0) << "the second frame is due 50 ms after the first";
  // Busy for 100 ms past the third frame's time (at 60 ms): it is that late.
  std::this_thread::sleep_for(std::chrono::milliseconds(160) - std::chrono::duration<double, std::milli>(clock.ElapsedMs()));
  const double late_ms = pacer.WaitFor(100.06);
  EXPECT_GE(late_ms, 99.0);
  EXPECT_LT(late_ms, 400.0) << "generous: a loaded machine oversleeps";
}

}  // namespace
}  // namespace fwslam
