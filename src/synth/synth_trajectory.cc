#include "fwslam/synth/synth_trajectory.h"

#include <algorithm>
#include <cmath>

#include "synth_random.h"

namespace fwslam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kGravity = 9.81;        // m/s^2, for the coordinated-turn bank angle.
constexpr double kGridStepM = 0.05;      // Arc-length step of the position grid, m.
constexpr double kGridMarginS = 2.0;     // Path extends this long before 0 and after the end, s.
constexpr double kSlowDriftWeight = 0.65;      // Share of the frequency drift in the slow sine (rest: half period).
constexpr double kStrokeVariation = 0.1;       // Slow stroke-to-stroke amplitude variation, fraction.
constexpr double kStrokeVariationPeriod = 1.7; // Its period in units of flap_drift_period_s.
constexpr double kFigure8TransitionShare = 0.06;  // Roll reversal at the crossing, fraction of the path.
constexpr uint64_t kJitterStream = 101;  // SynthRandom streams of this file.
constexpr uint64_t kPathStream = 102;

// Quintic smootherstep and its derivative: C2 at both ends, so the heading is
// C2 and the position C3 ("smooth, twice-differentiable" path).
double SmootherStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6.0 * x - 15.0) + 10.0);
}
double SmootherStepDerivative(double x) {
  if (x <= 0.0 || x >= 1.0) return 0.0;
  return 30.0 * x * x * (1.0 - x) * (1.0 - x);
}
// Its integral from 0 to x (x beyond 1: the step is 1 from there on).
double SmootherStepIntegral(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 0.5 + (x - 1.0);
  return x * x * x * x * (x * (x - 3.0) + 2.5);
}

Mat3 RotZ(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
Mat3 RotY(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
Mat3 RotX(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }

}  // namespace

SynthTrajectory::SynthTrajectory(const SynthOptions& options) : options_(options) {
  options_.Check();
  duration_ = options_.Duration();
  speed_ = options_.Speed();
  length_ = speed_ * duration_;
  const std::string& preset = options_.preset;
  // Turn shapes of FW-01..04 (paper Fig. 4): heading change and where it happens
  // along the flight, as fractions of the path so any duration shows the shape.
  if (preset == "slight") {
    turn_ = 35.0 * kDeg, turn_start_ = 0.2, turn_width_ = 0.6;
  } else if (preset == "sharp") {
    turn_ = 110.0 * kDeg, turn_start_ = 0.35, turn_width_ = 0.3;
  } else if (preset == "circle") {
    circle_ = true;
  } else if (preset == "figure8") {
    figure8_ = true;
    figure8_transition_ = kFigure8TransitionShare * length_;
  }
  // Coordinated turn: bank = atan(v^2 kappa / g), so the bank limit caps the
  // curvature. A turn is widened about its centre (the smootherstep's peak
  // slope is 15/8); a circle too short for a full turn flies part of one.
  max_curvature_ = kGravity * std::tan(options_.max_bank_deg * kDeg) / (speed_ * speed_);
  if (circle_) {
    circle_curvature_ = std::min(options_.circle_laps * 2 * kPi / length_, max_curvature_);
  } else if (figure8_) {
    // Each half turns a full 2 pi: the heading's integral over the first half
    // loses 2 w SmootherStepIntegral(1/2) to the roll reversal.
    circle_curvature_ = std::min(2 * kPi / (0.5 * length_ - 2 * figure8_transition_ * SmootherStepIntegral(0.5)),
                                 max_curvature_);
  } else if (turn_ > 0) {
    const double needed = turn_ * 15.0 / 8.0 / (max_curvature_ * length_);
    if (needed > turn_width_) {
      turn_start_ += 0.5 * (turn_width_ - needed);
      turn_width_ = needed;
    }
  }

  // Body (x forward, y left, z up) to camera (x right, y down, z forward),
  // optical axis pitched down by camera_pitch_deg.
  const double pitch = options_.camera_pitch_deg * kDeg;
  const Vec3 z_c(std::cos(pitch), 0.0, -std::sin(pitch));
  const Vec3 x_c(0.0, -1.0, 0.0);
  R_b_c_.col(0) = x_c;
  R_b_c_.col(1) = z_c.cross(x_c);
  R_b_c_.col(2) = z_c;

  // Horizontal positions: integrate (cos psi, sin psi) by Simpson's rule.
  grid_s0_ = -kGridMarginS * speed_;
  const double s_end = length_ + kGridMarginS * speed_;
  const int steps = static_cast<int>(std::ceil((s_end - grid_s0_) / kGridStepM));
  grid_ds_ = (s_end - grid_s0_) / steps;
  grid_xy_.resize(steps + 1);
  // Integrate forward from s = 0 (the origin) and backward for the margin.
  const int zero_index = static_cast<int>(std::round(-grid_s0_ / grid_ds_));
  grid_s0_ = -zero_index * grid_ds_;
  auto tangent = [this](double s) { return Vec2(std::cos(Heading(s)), std::sin(Heading(s))); };
  grid_xy_[zero_index] = Vec2::Zero();
  for (int i = zero_index; i < steps; ++i) {
    const double s = grid_s0_ + i * grid_ds_;
    grid_xy_[i + 1] = grid_xy_[i] + grid_ds_ / 6.0 *
        (tangent(s) + 4.0 * tangent(s + 0.5 * grid_ds_) + tangent(s + grid_ds_));
  }
  for (int i = zero_index; i > 0; --i) {
    const double s = grid_s0_ + i * grid_ds_;
    grid_xy_[i - 1] = grid_xy_[i] - grid_ds_ / 6.0 *
        (tangent(s) + 4.0 * tangent(s - 0.5 * grid_ds_) + tangent(s - grid_ds_));
  }

  SynthRandom path_random(options_.seed, kPathStream);
  altitude_phase_ = path_random.Uniform(0, 2 * kPi);

  // 3D path length by fine sampling.
  const int samples = std::max(2, static_cast<int>(std::ceil(length_ / kGridStepM)));
  Vec3 previous = SmoothPose(0.0).translation();
  for (int i = 1; i <= samples; ++i) {
    const Vec3 p = SmoothPose(duration_ * i / samples).translation();
    path_length_ += (p - previous).norm();
    previous = p;
  }

  // Flapping: the frequency drifts as a weighted sum of two slow sines whose
  // weights add to one, so it stays inside [min, max]; the phase is its exact
  // integral, so the drift is smooth.
  SynthRandom random(options_.seed, kJitterStream);
  flap_mean_hz_ = 0.5 * (options_.flap_hz_min + options_.flap_hz_max);
  flap_half_range_hz_ = 0.5 * (options_.flap_hz_max - options_.flap_hz_min);
  drift_omega_[0] = 2 * kPi / options_.flap_drift_period_s;
  drift_omega_[1] = 2 * kPi / (0.5 * options_.flap_drift_period_s);
  drift_weight_[0] = kSlowDriftWeight, drift_weight_[1] = 1.0 - kSlowDriftWeight;
  drift_phase_[0] = random.Uniform(0, 2 * kPi);
  drift_phase_[1] = random.Uniform(0, 2 * kPi);
  flap_phase0_ = random.Uniform(0, 2 * kPi);
  harmonic_phase_ = random.Uniform(0, 2 * kPi);
  yaw_phase_ = random.Uniform(0, 2 * kPi);
  roll_phase_ = random.Uniform(0, 2 * kPi);
  heave_phase_ = 0.5 * kPi + random.Uniform(-0.3, 0.3);  // Heave lags pitch by about a quarter cycle.
  amplitude_omega_ = 2 * kPi / (kStrokeVariationPeriod * options_.flap_drift_period_s);
  amplitude_phase_ = random.Uniform(0, 2 * kPi);
  constexpr int kVibrationComponents = 2;
  for (int i = 0; i < kVibrationComponents; ++i) {
    Vibration v;
    v.hz = random.Uniform(options_.vibration_hz_min, options_.vibration_hz_max);
    for (int a = 0; a < 3; ++a) {
      v.rotation_amplitude[a] = options_.vibration_deg * kDeg * random.Uniform(0.5, 1.0);
      v.rotation_phase[a] = random.Uniform(0, 2 * kPi);
      v.translation_amplitude[a] = options_.vibration_m * random.Uniform(0.5, 1.0);
      v.translation_phase[a] = random.Uniform(0, 2 * kPi);
    }
    vibrations_.push_back(v);
    vibration_hz_.push_back(v.hz);
  }
}

double SynthTrajectory::Heading(double s) const {
  if (circle_) return circle_curvature_ * s;
  if (figure8_) {
    // Curvature k (1 - 2 smootherstep) across the transition centred at half the path.
    const double start = 0.5 * (length_ - figure8_transition_);
    return circle_curvature_ *
           (s - 2 * figure8_transition_ * SmootherStepIntegral((s - start) / figure8_transition_));
  }
  const double u = s / length_;
  return turn_ * SmootherStep((u - turn_start_) / turn_width_);
}

double SynthTrajectory::Curvature(double s) const {
  if (circle_) return circle_curvature_;
  if (figure8_) {
    const double start = 0.5 * (length_ - figure8_transition_);
    return circle_curvature_ * (1.0 - 2.0 * SmootherStep((s - start) / figure8_transition_));
  }
  const double u = s / length_;
  return turn_ * SmootherStepDerivative((u - turn_start_) / turn_width_) / (turn_width_ * length_);
}

Vec2 SynthTrajectory::HorizontalPosition(double s) const {
  // Cubic Hermite between grid nodes with the exact unit tangents.
  const double x = (s - grid_s0_) / grid_ds_;
  const int last = static_cast<int>(grid_xy_.size()) - 2;
  const int i = std::clamp(static_cast<int>(std::floor(x)), 0, last);
  const double f = x - i;
  const double s0 = grid_s0_ + i * grid_ds_;
  const Vec2 m0 = grid_ds_ * Vec2(std::cos(Heading(s0)), std::sin(Heading(s0)));
  const Vec2 m1 = grid_ds_ * Vec2(std::cos(Heading(s0 + grid_ds_)), std::sin(Heading(s0 + grid_ds_)));
  const double f2 = f * f, f3 = f2 * f;
  return (2 * f3 - 3 * f2 + 1) * grid_xy_[i] + (f3 - 2 * f2 + f) * m0 +
         (-2 * f3 + 3 * f2) * grid_xy_[i + 1] + (f3 - f2) * m1;
}

double SynthTrajectory::Altitude(double t) const {
  return options_.altitude_m +
         options_.altitude_wave_m * std::sin(2 * kPi * t / options_.altitude_wave_period_s + altitude_phase_);
}

double SynthTrajectory::ClimbRate(double t) const {
  const double omega = 2 * kPi / options_.altitude_wave_period_s;
  return options_.altitude_wave_m * omega * std::cos(omega * t + altitude_phase_);
}

SE3 SynthTrajectory::SmoothPose(double t) const {
  const double s = speed_ * t;
  const Vec2 xy = HorizontalPosition(s);
  // Coordinated turn: bank into the turn (left turn, curvature > 0: left wing down).
  const double bank = -std::atan(speed_ * speed_ * Curvature(s) / kGravity);
  const double climb = std::atan2(ClimbRate(t), speed_);
  const Mat3 R_w_b = RotZ(Heading(s)) * RotY(-climb) * RotX(bank);
  SE3 T_w_c = SE3::Identity();
  T_w_c.linear() = R_w_b * R_b_c_;
  T_w_c.translation() = Vec3(xy.x(), xy.y(), Altitude(t));
  return T_w_c;
}

double SynthTrajectory::FlapFrequency(double t) const {
  double drift = 0;
  for (int i = 0; i < 2; ++i) drift += drift_weight_[i] * std::sin(drift_omega_[i] * t + drift_phase_[i]);
  return flap_mean_hz_ + flap_half_range_hz_ * drift;
}

double SynthTrajectory::FlapPhase(double t) const {
  double integral = flap_mean_hz_ * t;
  for (int i = 0; i < 2; ++i) {
    integral += flap_half_range_hz_ * drift_weight_[i] *
                (std::cos(drift_phase_[i]) - std::cos(drift_omega_[i] * t + drift_phase_[i])) / drift_omega_[i];
  }
  return flap_phase0_ + 2 * kPi * integral;
}

JitterSample SynthTrajectory::Jitter(double t) const {
  JitterSample j;
  if (!options_.jitter) return j;
  const double phase = FlapPhase(t);
  // Stroke-to-stroke amplitude varies slowly, as on a real flapper.
  const double gain = 1.0 + kStrokeVariation * std::sin(amplitude_omega_ * t + amplitude_phase_);
  const double h = options_.flap_harmonic_ratio;
  j.flap_rotation = gain * kDeg * Vec3(
      options_.flap_pitch_deg * (std::sin(phase) + h * std::sin(2 * phase + harmonic_phase_)),
      options_.flap_yaw_deg * std::sin(phase + yaw_phase_),
      options_.flap_roll_deg * std::sin(phase + roll_phase_));
  const Vec3 up_c = SmoothPose(t).linear().transpose() * Vec3::UnitZ();
  j.translation = gain * options_.flap_heave_m * std::sin(phase + heave_phase_) * up_c;
  for (const Vibration& v : vibrations_) {
    const double w = 2 * kPi * v.hz * t;
    for (int a = 0; a < 3; ++a) {
      j.vibration_rotation[a] += v.rotation_amplitude[a] * std::sin(w + v.rotation_phase[a]);
      j.translation[a] += v.translation_amplitude[a] * std::sin(w + v.translation_phase[a]);
    }
  }
  return j;
}

SE3 SynthTrajectory::TruePose(double t) const {
  const SE3 smooth = SmoothPose(t);
  const JitterSample j = Jitter(t);
  SE3 T_w_c = SE3::Identity();
  T_w_c.linear() = smooth.linear() * ExpSO3(j.flap_rotation) * ExpSO3(j.vibration_rotation);
  T_w_c.translation() = smooth.translation() + smooth.linear() * j.translation;
  return T_w_c;
}

void SynthTrajectory::HorizontalBounds(Vec2* min_xy, Vec2* max_xy) const {
  *min_xy = Vec2::Constant(1e300);
  *max_xy = Vec2::Constant(-1e300);
  constexpr int kSamples = 1000;
  for (int i = 0; i <= kSamples; ++i) {
    const Vec2 p = HorizontalPosition(length_ * i / kSamples);
    *min_xy = min_xy->cwiseMin(p);
    *max_xy = max_xy->cwiseMax(p);
  }
}

}  // namespace fwslam
