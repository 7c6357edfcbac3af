#pragma once
// Settings sections of the preprocessing front-end: Stabilizer.* and
// Enhancer.* (each with `enable`). Absent keys keep the defaults documented in
// preprocess/preprocessor.h and the stage headers, both stages on, so a plain
// ORB-SLAM3 camera settings file works unchanged.
//
// Keys (type, range; default):
//   Stabilizer.enable (bool; 1)                 Enhancer.enable (bool; 1)
//   Stabilizer.flow_width (int px, [32, 4096]; 160)
//   Stabilizer.flow_global_init (bool; 1)     Stabilizer.flow_normalize_exposure (bool; 1)
//   Stabilizer.flow_levels (int, [1, 8]; 2)     Stabilizer.flow_window (int px, [3, 63]; 15)
//   Stabilizer.flow_iterations (int, [1, 20]; 2)
//   Stabilizer.grid_cols, Stabilizer.grid_rows (int, [3, 200]; 24, 14)
//   Stabilizer.min_texture (double grey levels/px, [0, 255]; 2)
//   Stabilizer.huber_px (double px, (0, 100]; 1.0)
//   Stabilizer.lookahead_frames (int, [0, 60]; 3)
//   Stabilizer.window_s (double s, [0.2, 30]; 2.0)         path filter window
//   Stabilizer.band_low_hz, Stabilizer.band_high_hz (double Hz, [0.1, 1000]; 4, 15)
//   Stabilizer.spectrum_window_s (double s, [0.2, 30]; 3.0)
//   Stabilizer.min_flap_amplitude_deg (double deg, [0, 45]; 0.15)
//   Stabilizer.min_peak_ratio (double, [1, 1e6]; 6)
//   Stabilizer.cutoff_hz (double Hz, [0, 1000]; 0 = use the flapping estimate)
//   Stabilizer.no_flapping_cutoff_hz (double Hz, (0, 1000]; 12)
//   Stabilizer.warmup_cutoff_hz (double Hz, (0, 1000]; 4)
//   Stabilizer.max_correction_deg (double deg, (0, 89]; 10)
//   Stabilizer.map_grid_step (int px, [1, 256]; 16)
//   Stabilizer.mask_erosion (int px, [0, 100]; 3)
//   Enhancer.block_size (int px, [3, 1001]; 33)   Enhancer.downscale (int, [1, 16]; 4)
//   Enhancer.gain (double, (0, 100]; 1.5)         Enhancer.beta (double, [1, 100]; 3)
//   Enhancer.min_reference_std (double grey levels, [0, 255]; 24)
//   Enhancer.min_local_std (double grey levels, (0, 255]; 2)
//   Enhancer.headroom_sigmas (double, (0, 10]; 2)
//   Enhancer.mean_target (double grey levels, [0, 255]; 110)
//   Enhancer.mean_lift (double, [0, 1]; 0.5)
//   Enhancer.guided_radius (int px, [0, 100]; 4)  Enhancer.guided_eps (double, (0, 1]; 4e-4)
//   Enhancer.color_balance (bool; 1)
//   Enhancer.color_balance_strength (double, [0, 1]; 0.9)
//   Enhancer.color_balance_lightness_weight (double, [0, 1]; 0.5)

#include <string>

#include "fwslam/config/settings_reader.h"
#include "fwslam/preprocess/preprocessor.h"

namespace fwslam {

/// Reads Stabilizer.* and Enhancer.* into *config, recording every wrong or
/// out-of-range value in `reader` (the caller throws with ThrowIfErrors()).
void ReadPreprocessorConfig(SettingsReader& reader, PreprocessorConfig* config);

/// Two indented lines, "  Stabilizer: ..." and "  Enhancer: ...", with the
/// effective values (for DescribeSettings).
std::string DescribePreprocessorConfig(const PreprocessorConfig& config);

}  // namespace fwslam
