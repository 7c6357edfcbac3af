// Stabilizer.* / Enhancer.* parsing: every field from a non-default fixture,
// defaults when absent, key-naming errors on bad values.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "fwslam/core/error.h"
#include "fwslam/config/preprocess_settings.h"

namespace fwslam {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(FWSLAM_TEST_DATA_DIR) + "/" + name;
  std::ofstream(path) << "%YAML:1.0\n" << text;
  return path;
}

TEST(PreprocessSettings, ReadsEveryField) {
  SettingsReader reader(std::string(FWSLAM_SOURCE_DIR) + "/tests/config/data/preprocess_settings.yaml");
  PreprocessorConfig c;
  ReadPreprocessorConfig(reader, &c);
  ASSERT_FALSE(reader.HasErrors()) << reader.Errors().front();
  const StabilizerConfig& s = c.stabilizer;
  EXPECT_FALSE(c.stabilizer_enable);
  EXPECT_EQ(s.flow_width_px, 256);
  EXPECT_FALSE(s.flow_global_init);
  EXPECT_FALSE(s.flow_normalize_exposure);
  EXPECT_EQ(s.flow_levels, 5);
  EXPECT_EQ(s.flow_window_px, 21);
  EXPECT_EQ(s.flow_iterations, 4);
  EXPECT_EQ(s.grid_cols, 30);
  EXPECT_EQ(s.grid_rows, 17);
  EXPECT_DOUBLE_EQ(s.min_texture, 3.5);
  EXPECT_DOUBLE_EQ(s.fit.huber_px, 1.5);
  EXPECT_EQ(s.lookahead_frames, 5);
  EXPECT_DOUBLE_EQ(s.path_window_s, 2.5);
  EXPECT_DOUBLE_EQ(s.flapping.band_low_hz, 5.0);
  EXPECT_DOUBLE_EQ(s.flapping.band_high_hz, 12.0);
  EXPECT_DOUBLE_EQ(s.flapping.window_s, 4.0);
  EXPECT_DOUBLE_EQ(s.flapping.min_amplitude_deg, 0.3);
  EXPECT_DOUBLE_EQ(s.flapping.min_peak_ratio, 8.0);
  EXPECT_EQ(s.harmonics.harmonics, 3);
  EXPECT_DOUBLE_EQ(s.harmonics.periods, 2.5);
  EXPECT_DOUBLE_EQ(s.cutoff_override_hz, 7.5);
  EXPECT_DOUBLE_EQ(s.no_flapping_cutoff_hz, 11.0);
  EXPECT_DOUBLE_EQ(s.warmup_cutoff_hz, 3.5);
  EXPECT_DOUBLE_EQ(s.max_correction_deg, 6.0);
  EXPECT_EQ(s.warp.grid_step_px, 8);
  EXPECT_EQ(s.warp.mask_erosion_px, 5);
  const ContrastEnhancerConfig& e = c.enhancer;
  EXPECT_FALSE(c.enhancer_enable);
  EXPECT_EQ(e.block_size_px, 41);
  EXPECT_EQ(e.downscale, 2);
  EXPECT_DOUBLE_EQ(e.gain, 1.2);
  EXPECT_DOUBLE_EQ(e.beta, 2.5);
  EXPECT_DOUBLE_EQ(e.min_reference_std, 30.0);
  EXPECT_DOUBLE_EQ(e.min_local_std, 3.0);
  EXPECT_DOUBLE_EQ(e.headroom_sigmas, 2.5);
  EXPECT_DOUBLE_EQ(e.mean_target, 100.0);
  EXPECT_DOUBLE_EQ(e.mean_lift, 0.3);
  EXPECT_EQ(e.guided_radius_px, 3);
  EXPECT_DOUBLE_EQ(e.guided_eps, 0.001);
  EXPECT_FALSE(c.color_balance_enable);
  EXPECT_DOUBLE_EQ(c.color_balance.strength, 0.7);
  EXPECT_DOUBLE_EQ(c.color_balance.lightness_weight, 0.25);
  EXPECT_NO_THROW(c.Check());
  // Every key of the fixture was consumed (only the unrelated Camera.fx is unknown).
  EXPECT_EQ(reader.UnknownKeys(), std::vector<std::string>{"Camera.fx"});
  EXPECT_EQ(DescribePreprocessorConfig(c),
            "  Stabilizer: enable=0 flow_width=256 lookahead_frames=5 window_s=2.5 band=5-12Hz "
            "cutoff_hz=7.5 max_correction_deg=6\n"
            "  Enhancer: enable=0 block_size=41 gain=1.2 beta=2.5 guided_radius=3 guided_eps=0.001 "
            "color_balance=0\n");
}

TEST(PreprocessSettings, AbsentKeysKeepDefaultsWithBothStagesOn) {
  SettingsReader reader(WriteTemp("preprocess_plain.yaml", "Camera.fx: 500.0\n"));
  PreprocessorConfig c;
  ReadPreprocessorConfig(reader, &c);
  EXPECT_FALSE(reader.HasErrors());
  const PreprocessorConfig defaults;
  EXPECT_TRUE(c.stabilizer_enable);
  EXPECT_TRUE(c.enhancer_enable);
  EXPECT_EQ(c.stabilizer.flow_width_px, defaults.stabilizer.flow_width_px);
  EXPECT_EQ(c.stabilizer.lookahead_frames, defaults.stabilizer.lookahead_frames);
  EXPECT_DOUBLE_EQ(c.stabilizer.flapping.band_low_hz, 4.0);
  EXPECT_DOUBLE_EQ(c.stabilizer.flapping.band_high_hz, 15.0);
  EXPECT_DOUBLE_EQ(c.enhancer.beta, defaults.enhancer.beta);
}

TEST(PreprocessSettings, BadValuesNameTheirKeys) {
  const std::string path = WriteTemp("preprocess_bad.yaml",
                                     "Stabilizer.enable: maybe\n"
                                     "Stabilizer.flow_width: 8\n"
                                     "Stabilizer.lookahead_frames: 2.5\n"
                                     "Stabilizer.band_low_hz: 9.0\n"
                                     "Stabilizer.band_high_hz: 6.0\n"
                                     "Enhancer.gain: 0\n"
                                     "Enhancer.beta: \"high\"\n");
  SettingsReader reader(path);
  PreprocessorConfig c;
  ReadPreprocessorConfig(reader, &c);
  try {
    reader.ThrowIfErrors();
    FAIL() << "bad values accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": key 'Stabilizer.enable': expected a boolean (0/1 or true/false); "
                     "key 'Stabilizer.flow_width': value 8 must be in [32, 4096]; "
                     "key 'Stabilizer.lookahead_frames': expected an integer; "
                     "key 'Stabilizer.band_high_hz': must be greater than Stabilizer.band_low_hz; "
                     "key 'Enhancer.gain': value 0 must be positive; "
                     "key 'Enhancer.beta': expected a number");
  }
  // Bad values leave the defaults in place.
  EXPECT_EQ(c.stabilizer.flow_width_px, StabilizerConfig().flow_width_px);
  EXPECT_DOUBLE_EQ(c.enhancer.gain, ContrastEnhancerConfig().gain);
}

}  // namespace
}  // namespace fwslam
