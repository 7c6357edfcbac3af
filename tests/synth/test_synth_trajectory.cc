#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/core.hpp>

#include "fwslam/synth/synth_trajectory.h"

namespace fwslam {
namespace {

constexpr double kPi = 3.14159265358979323846;

SynthOptions Options(const std::string& preset, double seconds) {
  SynthOptions o;
  o.preset = preset;
  o.seconds = seconds;
  return o;
}

// Heading change (rad, unwrapped) of the horizontal velocity over the flight.
double TotalHeadingChange(const SynthTrajectory& trajectory) {
  double total = 0, previous = 0;
  constexpr int kSteps = 2000;
  for (int i = 0; i <= kSteps; ++i) {
    const double t = trajectory.Duration() * i / kSteps;
    const Vec3 v = trajectory.SmoothPose(t + 1e-4).translation() - trajectory.SmoothPose(t - 1e-4).translation();
    const double heading = std::atan2(v.y(), v.x());
    if (i > 0) total += std::remainder(heading - previous, 2 * kPi);
    previous = heading;
  }
  return total;
}

TEST(SynthTrajectory, PresetsHaveTheirShapeSpeedAndAltitude) {
  const std::pair<std::string, double> turns[] = {{"straight", 0.0}, {"slight", 35.0}, {"sharp", 110.0}, {"circle", 360.0}};
  for (const auto& [preset, degrees] : turns) {
    const SynthTrajectory trajectory(Options(preset, 10.0));
    EXPECT_NEAR(TotalHeadingChange(trajectory) * 180 / kPi, degrees, 0.05) << preset;
    // Constant ground speed (within the slow climb's share) and altitude range.
    for (double t = 0.1; t < 10.0; t += 0.7) {
      const Vec3 v = (trajectory.SmoothPose(t + 1e-4).translation() - trajectory.SmoothPose(t - 1e-4).translation()) / 2e-4;
      EXPECT_NEAR(v.head<2>().norm(), trajectory.Speed(), 1e-6) << preset << " t=" << t;
      EXPECT_NEAR(trajectory.SmoothPose(t).translation().z(), 25.0, 1.0 + 1e-9);
    }
    EXPECT_GT(trajectory.PathLength(), trajectory.Speed() * 10.0 - 1e-6);
    EXPECT_LT(trajectory.PathLength(), trajectory.Speed() * 10.0 * 1.002);
  }
  // The circle closes.
  const SynthTrajectory circle(Options("circle", 10.0));
  EXPECT_LT((circle.SmoothPose(10.0).translation() - circle.SmoothPose(0.0).translation()).head<2>().norm(), 1e-6);
}

// --laps: a circle flown 1.25 times passes over its start at 4/5 of the
// flight and flies on over the ground of its first quarter (merge tests).
TEST(SynthTrajectory, CircleLapsTurnThatManyTimes) {
  SynthOptions o = Options("circle", 15.0);
  o.speed_mps = 20.0;
  o.max_bank_deg = 50.0;
  o.circle_laps = 1.25;
  const SynthTrajectory trajectory(o);
  EXPECT_NEAR(TotalHeadingChange(trajectory) * 180 / kPi, 450.0, 0.05);
  EXPECT_LT((trajectory.SmoothPose(12.0).translation() - trajectory.SmoothPose(0.0).translation()).head<2>().norm(),
            1e-6);
  EXPECT_LT((trajectory.SmoothPose(15.0).translation() - trajectory.SmoothPose(3.0).translation()).head<2>().norm(),
            1e-6);
}

// The figure eight (loop tests): two full turns, the second the other way,
// passing over its start at half time along the same heading; the roll
// reversal between them keeps the bank limit.
TEST(SynthTrajectory, FigureEightCrossesItsStartAtHalfTime) {
  SynthOptions o = Options("figure8", 16.0);
  o.speed_mps = 15.0;
  o.max_bank_deg = 50.0;
  const SynthTrajectory trajectory(o);
  EXPECT_NEAR(TotalHeadingChange(trajectory), 0.0, 1e-3);
  const Vec3 start = trajectory.SmoothPose(0.0).translation();
  double closest = 1e300, closest_t = 0;
  for (double t = 4.0; t < 12.0; t += 0.01) {
    const double d = (trajectory.SmoothPose(t).translation() - start).head<2>().norm();
    if (d < closest) closest = d, closest_t = t;
  }
  EXPECT_LT(closest, 1.0);  // Metres, at 15 m/s: the crossing is over the start.
  EXPECT_NEAR(closest_t, 8.0, 0.2);
  const double limit = 9.81 * std::tan(50.0 * kPi / 180) / trajectory.Speed();
  auto heading = [&](double t) {
    const Vec3 v = trajectory.SmoothPose(t + 1e-4).translation() - trajectory.SmoothPose(t - 1e-4).translation();
    return std::atan2(v.y(), v.x());
  };
  for (double t = 0.05; t < 15.9; t += 0.05) {
    const double rate = std::abs(std::remainder(heading(t + 0.01) - heading(t), 2 * kPi)) / 0.01;
    EXPECT_LE(rate, limit * 1.001) << "t=" << t;
  }
}

// Short flights keep turns flyable: the coordinated-turn bank stays below
// max_bank_deg (yaw rate <= g tan(bank) / v); a 3 s circle flies part of one.
TEST(SynthTrajectory, ShortFlightsRespectTheBankLimit) {
  for (const std::string preset : {"slight", "sharp", "circle"}) {
    const SynthTrajectory trajectory(Options(preset, 3.0));
    const double limit = 9.81 * std::tan(30.0 * kPi / 180) / trajectory.Speed();
    double max_rate = 0;
    for (double t = 0; t < 3.0; t += 0.01) {
      auto heading = [&](double tt) {
        const Vec3 v = trajectory.SmoothPose(tt + 1e-4).translation() - trajectory.SmoothPose(tt - 1e-4).translation();
        return std::atan2(v.y(), v.x());
      };
      max_rate = std::max(max_rate, std::abs(std::remainder(heading(t + 0.005) - heading(t - 0.005), 2 * kPi)) / 0.01);
    }
    EXPECT_LT(max_rate, limit * 1.001) << preset;
    EXPECT_GT(max_rate, limit * 0.3) << preset;  // still a real turn
  }
  const SynthTrajectory circle(Options("circle", 3.0));
  EXPECT_NEAR(TotalHeadingChange(circle), 9.81 * std::tan(30.0 * kPi / 180) / circle.Speed() * 3.0, 1e-3);
}

TEST(SynthTrajectory, CameraLooksForwardAndDown) {
  SynthOptions o = Options("straight", 5.0);
  o.altitude_wave_m = 0;  // level flight: no climb pitch
  const SynthTrajectory trajectory(o);
  const Mat3 R = trajectory.SmoothPose(2.0).linear();
  EXPECT_NEAR(std::asin(-R.col(2).z()) * 180 / kPi, 30.0, 0.2);  // optical axis 30 deg below the horizon
  EXPECT_NEAR(R.col(0).z(), 0.0, 1e-9);                           // x right, level (no bank on a straight)
  EXPECT_GT(R.col(2).x(), 0.8);                                   // flying east
  EXPECT_NEAR((R.transpose() * R - Mat3::Identity()).norm(), 0.0, 1e-12);
}

TEST(SynthTrajectory, TruePoseIsSmoothPoseComposedWithJitter) {
  const SynthTrajectory trajectory(Options("sharp", 6.0));
  for (double t = 0.0; t < 6.0; t += 0.37) {
    const SE3 smooth = trajectory.SmoothPose(t), truth = trajectory.TruePose(t);
    const JitterSample j = trajectory.Jitter(t);
    const Mat3 expected = smooth.linear() * ExpSO3(j.flap_rotation) * ExpSO3(j.vibration_rotation);
    EXPECT_LT((truth.linear() - expected).norm(), 1e-12);
    EXPECT_LT((truth.translation() - smooth.translation() - smooth.linear() * j.translation).norm(), 1e-12);
    // Flapping of a few degrees, vibration far smaller, heave of a few cm.
    EXPECT_LT(j.flap_rotation.norm(), 4.0 * kPi / 180);
    EXPECT_LT(j.vibration_rotation.norm(), 0.25 * kPi / 180);
    EXPECT_LT(j.translation.norm(), 0.05);
  }
  SynthOptions no_jitter = Options("sharp", 6.0);
  no_jitter.jitter = false;
  const SynthTrajectory flat(no_jitter);
  EXPECT_TRUE(flat.TruePose(2.2).isApprox(flat.SmoothPose(2.2), 1e-15));
}

TEST(SynthTrajectory, FlapFrequencyDriftsInsideBandAndIsThePhaseDerivative) {
  SynthOptions o = Options("straight", 20.0);
  const SynthTrajectory trajectory(o);
  double lo = 1e9, hi = -1e9;
  for (double t = 0; t < 20.0; t += 0.01) {
    const double f = trajectory.FlapFrequency(t);
    lo = std::min(lo, f), hi = std::max(hi, f);
    const double numeric = (trajectory.FlapPhase(t + 1e-5) - trajectory.FlapPhase(t - 1e-5)) / 2e-5 / (2 * kPi);
    EXPECT_NEAR(numeric, f, 1e-5);
  }
  EXPECT_GE(lo, 6.0);
  EXPECT_LE(hi, 10.0);
  EXPECT_GT(hi - lo, 2.0);  // it really drifts
}

// The pitch jitter sampled at the frame rate (as in jitter.csv) has its
// spectral peak at the mean flapping frequency.
TEST(SynthTrajectory, JitterSpectrumPeaksAtFlappingFrequency) {
  for (const double hz : {6.0, 8.0, 10.0}) {
    SynthOptions o = Options("straight", 20.0);
    o.flap_hz_min = hz - 0.2, o.flap_hz_max = hz + 0.2;
    const SynthTrajectory trajectory(o);
    const int n = o.NumFrames();
    cv::Mat signal(1, n, CV_64F);
    double mean_hz = 0;
    for (int i = 0; i < n; ++i) {
      signal.at<double>(i) = trajectory.Jitter(i / o.fps).flap_rotation.x();
      mean_hz += trajectory.FlapFrequency(i / o.fps) / n;
    }
    cv::Mat spectrum;
    cv::dft(signal, spectrum, cv::DFT_COMPLEX_OUTPUT);
    int best = 1;
    double best_power = 0;
    for (int k = 1; k < n / 2; ++k) {
      const cv::Vec2d c = spectrum.at<cv::Vec2d>(k);
      const double power = c[0] * c[0] + c[1] * c[1];
      if (power > best_power) best_power = power, best = k;
    }
    // Within 0.25 Hz: the drift spreads the line over +-0.2 Hz, and at 10 Hz
    // the second harmonic aliases (30 - 20 Hz) onto the fundamental.
    EXPECT_NEAR(best * o.fps / n, mean_hz, 0.25) << hz;
    EXPECT_NEAR(mean_hz, hz, 0.2);
  }
}

}  // namespace
}  // namespace fwslam
