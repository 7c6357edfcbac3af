#include "fwslam/synth/synth_options.h"

#include <cmath>
#include <fstream>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {

void Require(bool ok, const std::string& message) {
  if (!ok) throw Error("fw_synth options: " + message);
}

}  // namespace

void PresetTableII(const std::string& preset, double* distance_m, double* duration_s) {
  // Paper Table II: flight distance (m) and duration (s) of FW-01..04.
  if (preset == "straight") {
    *distance_m = 163.29, *duration_s = 17.8;
  } else if (preset == "slight") {
    *distance_m = 255.26, *duration_s = 29.8;
  } else if (preset == "sharp") {
    *distance_m = 356.28, *duration_s = 42.8;
  } else if (preset == "circle") {
    *distance_m = 460.35, *duration_s = 59.8;
  } else if (preset == "figure8") {
    // Not in the paper: two of FW-04's circles, the second turning the other
    // way, crossing the first one's start at half time (loop tests).
    *distance_m = 2 * 460.35, *duration_s = 2 * 59.8;
  } else {
    throw Error("fw_synth options: unknown preset '" + preset +
                "' (expected straight, slight, sharp, circle or figure8)");
  }
}

double SynthOptions::Duration() const {
  if (seconds > 0) return seconds;
  double distance = 0, duration = 0;
  PresetTableII(preset, &distance, &duration);
  return duration;
}

double SynthOptions::Speed() const {
  if (speed_mps > 0) return speed_mps;
  double distance = 0, duration = 0;
  PresetTableII(preset, &distance, &duration);
  return distance / duration;
}

int SynthOptions::NumFrames() const {
  return static_cast<int>(std::floor(Duration() * fps + 1e-9));
}

void SynthOptions::Check() const {
  double distance = 0, duration = 0;
  PresetTableII(preset, &distance, &duration);
  Require(width >= 16 && height >= 16, "image size must be at least 16x16, got " +
                                           std::to_string(width) + "x" + std::to_string(height));
  Require(width <= 8192 && height <= 8192, "image size must be at most 8192x8192");
  Require(std::isfinite(seconds) && seconds >= 0, "seconds must be positive");
  Require(std::isfinite(fps) && fps > 0 && fps <= 1000, "fps must be in (0, 1000]");
  Require(NumFrames() >= 1, "seconds * fps must give at least one frame");
  Require(focal_ratio > 0.1 && focal_ratio < 10, "focal_ratio must be in (0.1, 10)");
  Require(std::abs(k1) < 1 && std::abs(k2) < 1 && std::abs(p1) < 0.1 && std::abs(p2) < 0.1 &&
              std::abs(k3) < 1, "distortion coefficients out of range");
  Require(camera_pitch_deg >= 0 && camera_pitch_deg <= 80, "camera_pitch_deg must be in [0, 80]");
  Require(speed_mps >= 0 && speed_mps <= 50, "speed must be in [0, 50] m/s (0 = preset)");
  Require(altitude_m > 2 && altitude_m <= 500, "altitude must be in (2, 500] m");
  Require(altitude_wave_m >= 0 && altitude_wave_m < altitude_m / 2,
          "altitude_wave_m must be in [0, altitude / 2)");
  Require(altitude_wave_period_s > 0, "altitude_wave_period_s must be positive");
  Require(max_bank_deg > 1 && max_bank_deg < 80, "max_bank_deg must be in (1, 80)");
  Require(std::isfinite(circle_laps) && circle_laps > 0 && circle_laps <= 10, "circle_laps must be in (0, 10]");
  Require(std::isfinite(flap_hz_min) && std::isfinite(flap_hz_max) && flap_hz_min > 0,
          "flapping frequency must be positive");
  Require(flap_hz_min <= flap_hz_max, "flap-hz A:B needs A <= B");
  Require(flap_drift_period_s > 0, "flap_drift_period_s must be positive");
  Require(flap_pitch_deg >= 0 && flap_yaw_deg >= 0 && flap_roll_deg >= 0 && flap_heave_m >= 0 &&
              flap_pitch_deg < 30 && flap_yaw_deg < 30 && flap_roll_deg < 30,
          "flapping amplitudes must be in [0, 30) deg and >= 0 m");
  Require(flap_harmonic_ratio >= 0 && flap_harmonic_ratio <= 1, "flap_harmonic_ratio must be in [0, 1]");
  Require(vibration_hz_min > 0 && vibration_hz_min <= vibration_hz_max,
          "vibration frequencies need 0 < min <= max");
  Require(vibration_deg >= 0 && vibration_m >= 0, "vibration amplitudes must be >= 0");
  Require(exposure_ms >= 0 && exposure_ms * 1e-3 <= 1.0 / fps, "exposure_ms must be in [0, 1000 / fps]");
  Require(blur_step_px > 0, "blur_step_px must be positive");
  Require(max_subexposures >= 1 && max_subexposures <= 64, "max_subexposures must be in [1, 64]");
  Require(illumination == "none" || illumination == "outdoor" || illumination == "dark-alternating",
          "unknown illumination '" + illumination + "' (expected none, outdoor or dark-alternating)");
  Require(dark_light > 0 && dark_light <= 1, "dark_light must be in (0, 1]");
  Require(dark_stretch_s > 0, "dark_stretch_s must be positive");
  Require(auto_exposure_tau_s >= 0, "auto_exposure_tau_s must be >= 0");
  Require(auto_exposure_max_gain >= 1, "auto_exposure_max_gain must be >= 1");
  Require(noise_read_dn >= 0 && noise_shot_gain >= 0, "noise parameters must be >= 0");
  Require(vignetting >= 0 && vignetting < 1, "vignetting must be in [0, 1)");
  Require(visibility_m > 0, "visibility_m must be positive");
  Require(std::isfinite(blackout_start_s) && std::isfinite(blackout_duration_s) && blackout_start_s >= 0 &&
              blackout_duration_s >= 0, "blackout START:DURATION needs START >= 0 and DURATION >= 0 s");
  for (const std::string& texture : textures) {
    Require(std::ifstream(texture).good(), "cannot read texture '" + texture + "'");
  }
  Require(ground_texel_m >= 0.01 && ground_texel_m <= 1, "ground_texel_m must be in [0.01, 1] m");
  Require(ground_margin_m >= 10, "ground_margin_m must be >= 10 m");
  Require(building_density >= 0 && tree_density >= 0 && pole_density >= 0,
          "object densities must be >= 0");
  Require(building_height_min_m > 0 && building_height_min_m <= building_height_max_m,
          "building heights need 0 < min <= max");
  Require(building_cluster_radius_m >= 0, "building_cluster_radius_m must be >= 0");
  Require(object_clearance_m >= 0 && object_clearance_m < altitude_m,
          "object_clearance_m must be in [0, altitude)");
  for (const SynthMarker& marker : markers) {
    Require(marker.radius_m > 0 && marker.normal_w.norm() > 1e-9, "markers need a radius > 0 and a normal");
  }
  Require(gps_rate_hz > 0 && gps_rate_hz <= 1000, "gps_rate_hz must be in (0, 1000]");
  Require(std::abs(gps_origin_lat_deg) <= 90 && std::abs(gps_origin_lon_deg) <= 180,
          "GPS origin out of range");
  Require(gps_walk_sigma_m >= 0 && gps_walk_vertical_sigma_m >= 0 && gps_white_sigma_m >= 0 &&
              gps_walk_tau_s > 0, "GPS noise parameters must be >= 0 (tau > 0)");
}

}  // namespace fwslam
