#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <utility>

#include "fwslam/core/error.h"
#include "fwslam/synth/synth_options.h"

#include "../testing/error_message.h"

namespace fwslam {
namespace {

std::string CheckError(const SynthOptions& options) {
  return test::ErrorMessage([&] { options.Check(); });
}

TEST(SynthOptions, DefaultsAreValidAndFollowTableII) {
  SynthOptions options;
  EXPECT_EQ(CheckError(options), "no error");
  EXPECT_DOUBLE_EQ(options.Duration(), 17.8);
  EXPECT_NEAR(options.Speed() * options.Duration(), 163.29, 1e-9);
  options.preset = "circle";
  EXPECT_NEAR(options.Speed(), 460.35 / 59.8, 1e-12);
  options.seconds = 10;
  EXPECT_EQ(options.NumFrames(), 300);
}

TEST(SynthOptions, BadOptionsGiveClearMessages) {
  SynthOptions o;
  o.width = -640;
  EXPECT_EQ(CheckError(o), "fw_synth options: image size must be at least 16x16, got -640x360");
  o = SynthOptions();
  o.flap_hz_min = 10, o.flap_hz_max = 6;
  EXPECT_EQ(CheckError(o), "fw_synth options: flap-hz A:B needs A <= B");
  o = SynthOptions();
  o.preset = "zigzag";
  EXPECT_EQ(CheckError(o), "fw_synth options: unknown preset 'zigzag' (expected straight, slight, sharp, circle or figure8)");
  o = SynthOptions();
  o.textures = {"/nonexistent/texture.png"};
  EXPECT_EQ(CheckError(o), "fw_synth options: cannot read texture '/nonexistent/texture.png'");
  o = SynthOptions();
  o.illumination = "night";
  EXPECT_EQ(CheckError(o),
            "fw_synth options: unknown illumination 'night' (expected none, outdoor or dark-alternating)");
  o = SynthOptions();
  o.seconds = -1;
  EXPECT_EQ(CheckError(o), "fw_synth options: seconds must be positive");
  o = SynthOptions();
  o.fps = 0;
  EXPECT_EQ(CheckError(o), "fw_synth options: fps must be in (0, 1000]");
  o = SynthOptions();
  o.blackout_duration_s = -2;
  EXPECT_EQ(CheckError(o), "fw_synth options: blackout START:DURATION needs START >= 0 and DURATION >= 0 s");
  o = SynthOptions();
  o.circle_laps = 0;
  EXPECT_EQ(CheckError(o), "fw_synth options: circle_laps must be in (0, 10]");
}

// The executable prints the one-line message and exits non-zero.
TEST(SynthOptions, ToolRejectsBadArguments) {
  const std::string tool = std::string(FWSLAM_BIN_DIR) + "/fw_synth";
  const std::string log = std::string(FWSLAM_TEST_DATA_DIR) + "/fw_synth_bad_args.log";
  auto run = [&](const std::string& args) {
    const int status = std::system((tool + " " + args + " > " + log + " 2>&1").c_str());
    std::string text;
    if (FILE* f = std::fopen(log.c_str(), "r")) {
      char buffer[512];
      while (std::fgets(buffer, sizeof(buffer), f)) text += buffer;
      std::fclose(f);
    }
    return std::make_pair(status, text);
  };
  const std::string out = std::string(FWSLAM_TEST_DATA_DIR) + "/fw_synth_bad";
  const std::pair<std::string, std::string> cases[] = {
      {"--preset zigzag",
       "fw_synth options: unknown preset 'zigzag' (expected straight, slight, sharp, circle or figure8)\n"},
      {"--preset straight --width -5", "fw_synth options: image size must be at least 16x16, got -5x360\n"},
      {"--preset straight --flap-hz 9:7", "fw_synth options: flap-hz A:B needs A <= B\n"},
      {"--preset straight --texture /nonexistent.png",
       "fw_synth options: cannot read texture '/nonexistent.png'\n"},
      {"--preset straight --seconds abc", "fw_synth: --seconds expects a number, got 'abc'\n"},
      {"--preset circle --blackout 4", "fw_synth: --blackout expects A:B, got '4'\n"},
  };
  for (const auto& [args, message] : cases) {
    const auto [status, text] = run(args + " --out " + out);
    EXPECT_NE(status, 0) << args;
    EXPECT_EQ(text, message) << args;
  }
}

}  // namespace
}  // namespace fwslam
