// ScaleMonitor (issue #18): the self-check fires on a map whose keyframe
// speed and scene depth (map units) shrink or grow together, and stays silent
// on what real flights do: a steady flight over uneven ground, a descent (the
// depth falls at the same speed), a slowdown (the speed falls over the same
// depth), and a new map's first windows.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "fwslam/core/error.h"
#include "fwslam/slam/scale_monitor.h"

namespace fwslam {
namespace {

constexpr double kKeyFrameRate = 6.0;  // Keyframes per second, as the test flights make.
constexpr double kSeconds = 12.0;

struct Outcome {
  int checks = 0;
  int collapses = 0;
  double first_collapse_s = -1.0;
};

// Feeds keyframes along a straight path: position(t) and depth(t) in map units.
Outcome Fly(const std::function<double(double)>& position, const std::function<double(double)>& depth,
            MapId map = MapId(0)) {
  ScaleMonitor monitor(ScaleMonitorOptions{});
  Outcome outcome;
  for (int k = 0; k <= static_cast<int>(kSeconds * kKeyFrameRate); ++k) {
    const double t = k / kKeyFrameRate;
    const std::optional<ScaleCheck> check = monitor.AddKeyFrame(map, t, Vec3(position(t), 0.0, 0.0), depth(t));
    if (!check) continue;
    ++outcome.checks;
    if (check->collapse) {
      if (outcome.collapses == 0) outcome.first_collapse_s = t;
      ++outcome.collapses;
    }
  }
  return outcome;
}

TEST(ScaleMonitor, SteadyFlightOverUnevenGroundIsSilent) {
  // Buildings passing under the camera move the median depth by +-30 %.
  const Outcome o = Fly([](double t) { return 0.3 * t; },
                        [](double t) { return 1.0 + 0.3 * std::sin(2.0 * t) * std::cos(0.7 * t); });
  EXPECT_GT(o.checks, 40);
  EXPECT_EQ(o.collapses, 0);
}

TEST(ScaleMonitor, DescentAndSlowdownAreSilent) {
  // The scene comes to a sixth of its depth over the flight (0.74 per 2 s
  // window, beyond the bound) at constant speed ...
  const Outcome descent = Fly([](double t) { return 0.3 * t; }, [](double t) { return std::exp(-0.15 * t); });
  EXPECT_EQ(descent.collapses, 0);
  // ... or the camera slows to a third of its speed over the same depth.
  const Outcome slowdown = Fly([](double t) { return 0.3 * (t - 0.045 * t * t); }, [](double) { return 1.0; });
  EXPECT_EQ(slowdown.collapses, 0);
}

TEST(ScaleMonitor, ShrinkingMapIsFoundAfterTwoWindows) {
  // Both fall as exp(-0.2 t) (test_scale.cc's collapsing flight: ~0.21 per s).
  constexpr double kRate = 0.2;
  const Outcome o = Fly([](double t) { return 0.3 * (1.0 - std::exp(-kRate * t)) / kRate; },
                        [](double t) { return std::exp(-kRate * t); });
  EXPECT_GT(o.collapses, 0);
  // Two 2 s windows are needed; from there every check sees it.
  EXPECT_NEAR(o.first_collapse_s, 4.0, 0.2);
  EXPECT_EQ(o.collapses, o.checks);
}

TEST(ScaleMonitor, GrowingMapIsFound) {
  constexpr double kRate = 0.2;
  const Outcome o = Fly([](double t) { return 0.3 * (std::exp(kRate * t) - 1.0) / kRate; },
                        [](double t) { return std::exp(kRate * t); });
  EXPECT_EQ(o.collapses, o.checks);
  EXPECT_GT(o.checks, 0);
}

TEST(ScaleMonitor, ANewMapStartsItsHistoryAgain) {
  ScaleMonitor monitor(ScaleMonitorOptions{});
  for (int k = 0; k <= 30; ++k) monitor.AddKeyFrame(MapId(0), k / kKeyFrameRate, Vec3(0.3 * k, 0, 0), 1.0);
  // 5 s of history in map 0; the first keyframes of map 1 have none.
  EXPECT_FALSE(monitor.AddKeyFrame(MapId(1), 5.2, Vec3::Zero(), 1.0).has_value());
  EXPECT_FALSE(monitor.AddKeyFrame(MapId(1), 6.0, Vec3(1, 0, 0), 1.0).has_value());
}

TEST(ScaleMonitor, BadOptionsThrow) {
  ScaleMonitorOptions options;
  options.max_change = 1.0;
  EXPECT_THROW(ScaleMonitor{options}, Error);
}

}  // namespace
}  // namespace fwslam
