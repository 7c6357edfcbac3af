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

TEST(RealtimePacer, SummarizesLatenessAndTheCameraBufferItTakes) {
  const LatenessSummary none = SummarizeLateness({}, 30.0);
  EXPECT_EQ(none.max_ms, 0.0);
  EXPECT_EQ(none.camera_buffer_frames, 0);
  // At 25 FPS (40 ms period): 90 ms late waited while 3 newer frames came.
  const LatenessSummary s = SummarizeLateness({0.0, 10.0, 90.0, 50.0, 20.0}, 25.0);
  EXPECT_EQ(s.median_ms, 20.0);
  EXPECT_EQ(s.max_ms, 90.0);
  EXPECT_EQ(s.last_ms, 20.0);
  EXPECT_EQ(s.camera_buffer_frames, 3);
  EXPECT_EQ(s.frames_over_a_period, 2);
}

}  // namespace
}  // namespace fwslam

namespace fwslam {
namespace {

TEST(LatenessMonitor, BehindFromAFrameTooLateUntilOneNearlyOnTime) {
  LatenessMonitor monitor(/*enter_ms=*/100.0, /*leave_ms=*/33.0);
  // A 30 FPS camera; wall times from an arbitrary origin.
  EXPECT_FALSE(monitor.Update(10.0, 5000.0));  // The first frame is on time by definition.
  EXPECT_FALSE(monitor.Update(10.0 + 1 / 30.0, 5000.0 + 1000 / 30.0 + 60.0));  // 60 ms late.
  EXPECT_NEAR(monitor.LatenessMs(), 60.0, 1e-9);
  EXPECT_TRUE(monitor.Update(10.0 + 2 / 30.0, 5000.0 + 2000 / 30.0 + 120.0));  // 120 ms: behind.
  EXPECT_TRUE(monitor.Update(10.0 + 3 / 30.0, 5000.0 + 3000 / 30.0 + 50.0));   // Catching up: still behind.
  EXPECT_TRUE(monitor.Behind());
  EXPECT_FALSE(monitor.Update(10.0 + 4 / 30.0, 5000.0 + 4000 / 30.0 + 20.0));  // Under 33 ms: caught up.
  // A camera that drops frames while the system is slow hands newer ones: time-stamped gaps are not late.
  EXPECT_FALSE(monitor.Update(12.0, 5000.0 + 2000.0 + 10.0));
  EXPECT_NEAR(monitor.LatenessMs(), 10.0, 1e-9);
}

}  // namespace
}  // namespace fwslam
