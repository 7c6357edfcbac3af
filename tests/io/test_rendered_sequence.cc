// Reads a sequence rendered by fw_synth (the CTest fixture seq_straight_clean)
// through config and io, as mono_fw does: its camera.yaml loads cleanly and
// matches config/fw_synth_640x360.yaml, and ImageSequence finds every frame
// with times.txt timestamps that agree with rgb.txt.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fwslam/core/error.h"
#include "fwslam/io/image_sequence.h"
#include "fwslam/config/settings.h"

namespace fwslam {
namespace {

namespace fs = std::filesystem;

const fs::path kSequence = fs::path(FWSLAM_TEST_DATA_DIR) / "straight_clean";

const PinholeRadTanCamera& RadTan(const Settings& settings) {
  const auto* camera = dynamic_cast<const PinholeRadTanCamera*>(settings.camera.get());
  if (!camera) throw Error(settings.path + ": not a PinHole camera");
  return *camera;
}

TEST(RenderedSequence, CameraYamlMatchesTheShippedSettings) {
  const Settings rendered = LoadSettings((kSequence / "camera.yaml").string());
  const Settings shipped = LoadSettings(std::string(FWSLAM_SOURCE_DIR) + "/config/fw_synth_640x360.yaml");
  EXPECT_TRUE(rendered.warnings.empty()) << rendered.warnings.front();
  EXPECT_EQ(rendered.width, shipped.width);
  EXPECT_EQ(rendered.height, shipped.height);
  EXPECT_EQ(rendered.fps, shipped.fps);
  const auto& a = RadTan(rendered);
  const auto& b = RadTan(shipped);
  EXPECT_NEAR(a.Intrinsics().fx, b.Intrinsics().fx, 1e-9);
  EXPECT_NEAR(a.Intrinsics().fy, b.Intrinsics().fy, 1e-9);
  EXPECT_NEAR(a.Intrinsics().cx, b.Intrinsics().cx, 1e-9);
  EXPECT_NEAR(a.Intrinsics().cy, b.Intrinsics().cy, 1e-9);
  EXPECT_NEAR(a.Coefficients().k1, b.Coefficients().k1, 1e-12);
  EXPECT_NEAR(a.Coefficients().k2, b.Coefficients().k2, 1e-12);
  EXPECT_NEAR(a.Coefficients().p1, b.Coefficients().p1, 1e-12);
  EXPECT_NEAR(a.Coefficients().p2, b.Coefficients().p2, 1e-12);
  EXPECT_NEAR(a.Coefficients().k3, b.Coefficients().k3, 1e-12);
}

TEST(RenderedSequence, EveryFrameReadsWithTimesTxtTimestamps) {
  const Settings settings = LoadSettings((kSequence / "camera.yaml").string());
  const auto sequence = ImageSequence::Open(kSequence.string(), settings.fps);
  EXPECT_EQ(sequence->source(), ImageSequence::Source::kSequenceFolder);
  // The fixture renders 10 s at Camera.fps.
  EXPECT_EQ(sequence->size(), static_cast<size_t>(std::lround(10.0 * settings.fps)));
  // rgb.txt lists the same frames at the same times.
  std::ifstream rgb(kSequence / "rgb.txt");
  std::string line;
  size_t i = 0;
  while (std::getline(rgb, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    double t = 0;
    std::string file;
    in >> t >> file;
    ASSERT_LT(i, sequence->size());
    EXPECT_NEAR(sequence->timestamp(i), t, 1e-6) << line;
    EXPECT_EQ(fs::path(sequence->FrameName(i)).filename(), fs::path(file).filename()) << line;
    ++i;
  }
  EXPECT_EQ(i, sequence->size());
  for (size_t k = 0; k < sequence->size(); k += sequence->size() / 5) {
    const auto frame = sequence->Read(k);
    ASSERT_TRUE(frame.ok()) << frame.error;
    EXPECT_EQ(frame.image.cols, settings.input_width);
    EXPECT_EQ(frame.image.rows, settings.input_height);
    EXPECT_EQ(frame.image.type(), CV_8UC3);
  }
}

}  // namespace
}  // namespace fwslam
