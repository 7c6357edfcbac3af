#pragma once
// Options of the synthetic flapping-wing sequence renderer (fw_synth). Every
// quantity has its unit in the comment; defaults give a 640x360, 30 fps
// sequence shaped like the paper's FW-01..04 flights (Table II).
//
// Presets (the base path starts at the world origin heading east, 25 m up):
//   straight  FW-01: straight line.
//   slight    FW-02: a 35 deg left turn over the middle 60 % of the flight.
//   sharp     FW-03: a 110 deg left turn over the middle 30 % of the flight.
//   circle    FW-04: one full left circle over the flight.
// Shapes scale with the duration (the turn happens within any --seconds), at
// the preset's Table II speed; turns are widened when the coordinated-turn
// bank would exceed max_bank_deg, so a short circle flies part of a circle.

#include <cstdint>
#include <string>
#include <vector>

#include "fwslam/core/types.h"

namespace fwslam {

/// A small bright disc placed in the scene so tests can check that the
/// ground truth matches the pixels. Markers with centre z == 0 and normal +z
/// are painted into the ground texture; any other is drawn as a thin disc
/// (a planar polygon) facing `normal`.
struct SynthMarker {
  Vec3 center_w = Vec3::Zero();   ///< World position, m (ENU).
  Vec3 normal_w = Vec3::UnitZ();  ///< Side the disc faces.
  double radius_m = 0.4;          ///< Disc radius, m.
};

struct SynthOptions {
  // --- Sequence ---
  std::string preset = "straight";   ///< straight | slight | sharp | circle (paper FW-01..04) | figure8.
  int width = 640;                   ///< Image width, px.
  int height = 360;                  ///< Image height, px.
  double seconds = 0.0;              ///< Duration, s; 0 = the preset's Table II duration.
  double fps = 30.0;                 ///< Frame rate, Hz.
  uint64_t seed = 1;                 ///< Every random choice derives from it (bit-identical output).

  // --- Camera (PinholeRadTanCamera, OpenCV's radial-tangential model) ---
  double focal_ratio = 0.8;          ///< fx = fy = focal_ratio * width, px.
  double k1 = -0.08, k2 = 0.012, p1 = 0.0004, p2 = -0.0003, k3 = 0.0;  ///< Lens distortion.
  double camera_pitch_deg = 30.0;    ///< Downward pitch of the optical axis below the horizon, deg.

  // --- Base path ---
  double speed_mps = 0.0;            ///< Flight speed, m/s; 0 = the preset's (Table II length / duration).
  double altitude_m = 25.0;          ///< Mean altitude above the ground, m.
  double altitude_wave_m = 1.0;      ///< Amplitude of a slow altitude undulation, m.
  double altitude_wave_period_s = 12.0;  ///< Period of that undulation, s.
  double max_bank_deg = 30.0;        ///< Turns are widened so the coordinated-turn bank stays below this, deg
                                     ///< (a short circle flies part of a circle of the smallest such radius).
  double circle_laps = 1.0;          ///< circle: full turns over the flight (1.25: back over the start, then
                                     ///< a quarter of the circle again over the same ground) (--laps N).

  // --- Flapping-wing jitter (camera frame: x right, y down, z forward) ---
  bool jitter = true;                ///< false: no flapping and no motor vibration (--no-jitter).
  double flap_hz_min = 6.0;          ///< Flapping frequency drifts inside [min, max], Hz (--flap-hz A:B).
  double flap_hz_max = 10.0;
  double flap_drift_period_s = 15.0; ///< Slowest period of the frequency drift, s (a second one is half as long).
  double flap_pitch_deg = 3.0;       ///< Pitch amplitude (about camera x), deg.
  double flap_yaw_deg = 0.6;         ///< Yaw amplitude (about camera y), deg.
  double flap_roll_deg = 1.0;        ///< Roll amplitude (about camera z), deg.
  double flap_heave_m = 0.03;        ///< Vertical (world z) oscillation amplitude, m.
  double flap_harmonic_ratio = 0.15; ///< Second-harmonic amplitude relative to the fundamental.
  double vibration_hz_min = 40.0;    ///< Motor vibration frequencies are drawn in [min, max], Hz.
  double vibration_hz_max = 120.0;
  double vibration_deg = 0.08;       ///< Motor vibration amplitude per axis, deg.
  double vibration_m = 0.0005;       ///< Motor vibration translation amplitude per axis, m.

  // --- Exposure, blur, illumination, noise ---
  bool blur = true;                  ///< false: one instantaneous render per frame (--no-blur).
  double exposure_ms = 3.0;          ///< Exposure time, ms (motion blur integrates over it).
  double blur_step_px = 1.0;         ///< Max image motion between sub-exposure renders, px.
  int max_subexposures = 10;         ///< Cap on sub-exposure renders per frame.
  std::string illumination = "none"; ///< none | outdoor | dark-alternating.
  double dark_light = 0.3;           ///< dark-alternating: scene light in the dark stretches, fraction (0, 1] (--dark-light).
  double dark_stretch_s = 2.0;       ///< dark-alternating: length of each bright and each dark stretch, s (--dark-stretch).
  double auto_exposure_tau_s = 0.0;  ///< Camera auto-exposure: its gain follows 1 / light with this first-order
                                     ///< lag, s; 0 = fixed gain (--auto-exposure TAU). The sensor noise is
                                     ///< amplified by that gain, as a real sensor's analogue gain does.
  double auto_exposure_max_gain = 8.0;  ///< Cap on the auto-exposure gain, >= 1 (--auto-exposure-max-gain).
  double noise_read_dn = 1.2;        ///< Read-noise standard deviation, grey levels (always on).
  double noise_shot_gain = 0.012;    ///< Shot-noise variance per grey level of signal.
  double vignetting = 0.12;          ///< Brightness loss at the image corners, fraction.
  double visibility_m = 450.0;       ///< Haze: e-folding distance of the aerial perspective, m.
  /// Black frames (a covered lens, a dropped video link: nothing but the
  /// sensor's read noise) from blackout_start_s for blackout_duration_s; 0: none
  /// (--blackout START:DURATION). The camera flies on; the ground truth has those frames.
  double blackout_start_s = 0.0;
  double blackout_duration_s = 0.0;

  // --- Scene ---
  std::vector<std::string> textures; ///< Optional images used for ground fields and facades (--texture).
  double ground_texel_m = 0.08;      ///< Finest ground texture sample spacing, m.
  double ground_margin_m = 160.0;    ///< Textured ground beyond the path's bounding box, m.
  double building_density = 0.8;     ///< Buildings per 1000 m^2.
  double building_height_min_m = 4.0;   ///< Building wall heights are drawn in [min, max], m
  double building_height_max_m = 16.0;  ///< (--building-height A:B; capped below the path's clearance).
  /// 0: buildings spread uniformly. > 0: they stand in clusters (a town's
  /// blocks) of about 8 attempts each, within this radius of the cluster's
  /// centre (overlapping ones are dropped), m (--building-clusters R).
  double building_cluster_radius_m = 0.0;
  double tree_density = 1.5;         ///< Trees per 1000 m^2.
  double pole_density = 0.6;         ///< Poles per 1000 m^2.
  double object_clearance_m = 6.0;   ///< Objects stay at least this far below the camera path, m.
  std::vector<SynthMarker> markers;  ///< Test markers (none in normal sequences).

  // --- GPS ---
  double gps_rate_hz = 10.0;         ///< GPS fix rate, Hz.
  double gps_origin_lat_deg = 30.5145;   ///< LocalCartesian origin (ENU world origin).
  double gps_origin_lon_deg = 114.4090;
  double gps_origin_alt_m = 35.0;
  double gps_walk_sigma_m = 1.0;     ///< Stationary std of the Gauss-Markov horizontal error, m.
  double gps_walk_vertical_sigma_m = 1.8;  ///< Same, vertical, m.
  double gps_walk_tau_s = 20.0;      ///< Correlation time of the Gauss-Markov error, s.
  double gps_white_sigma_m = 0.3;    ///< White noise on top, m (vertical: 1.5x).

  /// Throws Error with a one-line message naming the first bad option.
  void Check() const;
  /// Duration after resolving the preset default, s.
  double Duration() const;
  /// Speed after resolving the preset default, m/s.
  double Speed() const;
  int NumFrames() const;
  /// Whether a frame at time t (s) is black (blackout_start_s <= t < start + duration).
  bool InBlackout(double t) const {
    return blackout_duration_s > 0 && t >= blackout_start_s && t < blackout_start_s + blackout_duration_s;
  }
};

/// Paper Table II: flight distance (m) and duration (s) of FW-01..04 for a
/// preset name; throws Error for an unknown preset.
void PresetTableII(const std::string& preset, double* distance_m, double* duration_s);

}  // namespace fwslam
