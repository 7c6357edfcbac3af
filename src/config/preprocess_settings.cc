#include "fwslam/config/preprocess_settings.h"

#include <limits>
#include <sstream>
#include <string>

namespace fwslam {
namespace {
// A number in (0, max]; on zero or less the error names the key and the default stays.
void ReadPositive(SettingsReader& reader, const std::string& key, double* value, double max) {
  double read = *value;
  if (!reader.Read(key, &read, -std::numeric_limits<double>::infinity(), max)) return;
  if (read <= 0) {
    std::ostringstream text;
    text << "value " << read << " must be positive";
    reader.AddError(key, text.str());
    return;
  }
  *value = read;
}
}  // namespace

void ReadPreprocessorConfig(SettingsReader& reader, PreprocessorConfig* config) {
  StabilizerConfig& s = config->stabilizer;
  reader.Read("Stabilizer.enable", &config->stabilizer_enable);
  reader.Read("Stabilizer.flow_width", &s.flow_width_px, 32, 4096);
  reader.Read("Stabilizer.flow_global_init", &s.flow_global_init);
  reader.Read("Stabilizer.flow_normalize_exposure", &s.flow_normalize_exposure);
  reader.Read("Stabilizer.flow_levels", &s.flow_levels, 1, 8);
  reader.Read("Stabilizer.flow_window", &s.flow_window_px, 3, 63);
  reader.Read("Stabilizer.flow_iterations", &s.flow_iterations, 1, 20);
  reader.Read("Stabilizer.grid_cols", &s.grid_cols, 3, 200);
  reader.Read("Stabilizer.grid_rows", &s.grid_rows, 3, 200);
  reader.Read("Stabilizer.min_texture", &s.min_texture, 0.0, 255.0);
  ReadPositive(reader, "Stabilizer.huber_px", &s.fit.huber_px, 100.0);
  reader.Read("Stabilizer.lookahead_frames", &s.lookahead_frames, 0, 60);
  reader.Read("Stabilizer.window_s", &s.path_window_s, 0.2, 30.0);
  reader.Read("Stabilizer.band_low_hz", &s.flapping.band_low_hz, 0.1, 1000.0);
  reader.Read("Stabilizer.band_high_hz", &s.flapping.band_high_hz, 0.1, 1000.0);
  if (s.flapping.band_high_hz <= s.flapping.band_low_hz)
    reader.AddError("Stabilizer.band_high_hz", "must be greater than Stabilizer.band_low_hz");
  reader.Read("Stabilizer.spectrum_window_s", &s.flapping.window_s, 0.2, 30.0);
  if (s.flapping.min_window_s > s.flapping.window_s) s.flapping.min_window_s = s.flapping.window_s;
  reader.Read("Stabilizer.min_flap_amplitude_deg", &s.flapping.min_amplitude_deg, 0.0, 45.0);
  reader.Read("Stabilizer.min_peak_ratio", &s.flapping.min_peak_ratio, 1.0, 1e6);
  reader.Read("Stabilizer.flap_harmonics", &s.harmonics.harmonics, 0, 10);
  reader.Read("Stabilizer.flap_harmonics_periods", &s.harmonics.periods, 1.0, 20.0);
  reader.Read("Stabilizer.cutoff_hz", &s.cutoff_override_hz, 0.0, 1000.0);
  ReadPositive(reader, "Stabilizer.no_flapping_cutoff_hz", &s.no_flapping_cutoff_hz, 1000.0);
  ReadPositive(reader, "Stabilizer.warmup_cutoff_hz", &s.warmup_cutoff_hz, 1000.0);
  ReadPositive(reader, "Stabilizer.max_correction_deg", &s.max_correction_deg, 89.0);
  reader.Read("Stabilizer.map_grid_step", &s.warp.grid_step_px, 1, 256);
  reader.Read("Stabilizer.mask_erosion", &s.warp.mask_erosion_px, 0, 100);

  ContrastEnhancerConfig& e = config->enhancer;
  reader.Read("Enhancer.enable", &config->enhancer_enable);
  reader.Read("Enhancer.block_size", &e.block_size_px, 3, 1001);
  reader.Read("Enhancer.downscale", &e.downscale, 1, 16);
  if (e.block_size_px < 2 * e.downscale)
    reader.AddError("Enhancer.block_size", "must be at least twice Enhancer.downscale");
  ReadPositive(reader, "Enhancer.gain", &e.gain, 100.0);
  reader.Read("Enhancer.beta", &e.beta, 1.0, 100.0);
  reader.Read("Enhancer.min_reference_std", &e.min_reference_std, 0.0, 255.0);
  ReadPositive(reader, "Enhancer.min_local_std", &e.min_local_std, 255.0);
  ReadPositive(reader, "Enhancer.headroom_sigmas", &e.headroom_sigmas, 10.0);
  reader.Read("Enhancer.mean_target", &e.mean_target, 0.0, 255.0);
  reader.Read("Enhancer.mean_lift", &e.mean_lift, 0.0, 1.0);
  reader.Read("Enhancer.guided_radius", &e.guided_radius_px, 0, 100);
  ReadPositive(reader, "Enhancer.guided_eps", &e.guided_eps, 1.0);
  reader.Read("Enhancer.color_balance", &config->color_balance_enable);
  reader.Read("Enhancer.color_balance_strength", &config->color_balance.strength, 0.0, 1.0);
  reader.Read("Enhancer.color_balance_lightness_weight", &config->color_balance.lightness_weight, 0.0, 1.0);
}

std::string DescribePreprocessorConfig(const PreprocessorConfig& config) {
  const StabilizerConfig& s = config.stabilizer;
  const ContrastEnhancerConfig& e = config.enhancer;
  std::ostringstream out;
  out << "  Stabilizer: enable=" << config.stabilizer_enable << " flow_width=" << s.flow_width_px
      << " lookahead_frames=" << s.lookahead_frames << " window_s=" << s.path_window_s << " band="
      << s.flapping.band_low_hz << "-" << s.flapping.band_high_hz << "Hz cutoff_hz=";
  if (s.cutoff_override_hz > 0) {
    out << s.cutoff_override_hz;
  } else {
    out << "flapping";
  }
  out << " max_correction_deg=" << s.max_correction_deg << "\n";
  out << "  Enhancer: enable=" << config.enhancer_enable << " block_size=" << e.block_size_px
      << " gain=" << e.gain << " beta=" << e.beta << " guided_radius=" << e.guided_radius_px
      << " guided_eps=" << e.guided_eps << " color_balance=" << config.color_balance_enable << "\n";
  return out.str();
}

}  // namespace fwslam
