// The Preprocessor chain: stage switches, look-ahead, outputs and stage times.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/preprocess/preprocessor.h"
#include "synthetic_rotation.h"

namespace fwslam {
namespace {

std::vector<PreprocessedFrame> RunChain(const PreprocessorConfig& config, const std::vector<cv::Mat>& images) {
  const auto camera = testing::TestCamera();
  Preprocessor preprocessor(config, camera, 30.0);
  std::vector<PreprocessedFrame> out;
  for (size_t i = 0; i < images.size(); ++i) {
    if (auto frame = preprocessor.Push(i / 30.0, images[i])) out.push_back(std::move(*frame));
  }
  for (auto& frame : preprocessor.Flush()) out.push_back(std::move(frame));
  return out;
}

std::vector<cv::Mat> ColourFrames(int count) {
  testing::JitterSpec spec;
  spec.seconds = count / 30.0;
  const auto seq = testing::MakeJitterSequence(testing::TestCamera(), spec);
  std::vector<cv::Mat> frames;
  for (const cv::Mat& grey : seq.images) {
    cv::Mat bgr;
    cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
    frames.push_back(bgr + cv::Scalar(0, 5, 20));  // Warm cast.
  }
  return frames;
}

TEST(Preprocessor, FullChainWithColour) {
  PreprocessorConfig config;
  config.keep_colour = true;
  const auto frames = ColourFrames(12);
  const auto out = RunChain(config, frames);
  ASSERT_EQ(out.size(), frames.size());
  for (size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].index, static_cast<int>(i));
    EXPECT_DOUBLE_EQ(out[i].timestamp, i / 30.0);
    EXPECT_TRUE(out[i].undistorted);
    EXPECT_EQ(out[i].grey.type(), CV_8UC1);
    EXPECT_EQ(out[i].colour.type(), CV_8UC3);
    EXPECT_EQ(out[i].mask.type(), CV_8UC1);
    EXPECT_EQ(out[i].grey.size(), frames[i].size());
    for (const char* stage : {"flow", "fit", "fft", "remap", "enhance", "colour"}) {
      EXPECT_NE(std::find_if(out[i].times.Entries().begin(), out[i].times.Entries().end(),
                             [&](const auto& e) { return e.first == stage; }),
                out[i].times.Entries().end())
          << stage;
    }
  }
  // The cast is balanced in the colour output (strength 0.9 leaves 10 %).
  const cv::Vec2d before = ColorBalance::SignedChromaMeans(frames[5]);
  const cv::Vec2d after = ColorBalance::SignedChromaMeans(out[5].colour);
  EXPECT_LT(std::hypot(after[0], after[1]), 0.2 * std::hypot(before[0], before[1]));
}

// A colour camera without a colour output: only the grey image is warped, and
// it is what the chain makes with the colour output on (converting to grey
// before or after the bilinear warp differs by rounding only).
TEST(Preprocessor, ColourInputGreyOutputMatchesTheColourChain) {
  const auto frames = ColourFrames(12);
  PreprocessorConfig grey_only;
  PreprocessorConfig with_colour;
  with_colour.keep_colour = true;
  const auto grey = RunChain(grey_only, frames);
  const auto colour = RunChain(with_colour, frames);
  ASSERT_EQ(grey.size(), colour.size());
  for (size_t i = 0; i < grey.size(); ++i) {
    EXPECT_TRUE(grey[i].colour.empty());
    EXPECT_EQ(grey[i].stabilized_grey.type(), CV_8UC1);
    EXPECT_EQ(cv::countNonZero(grey[i].mask != colour[i].mask), 0) << "frame " << i;
    cv::Mat difference;
    cv::absdiff(grey[i].stabilized_grey, colour[i].stabilized_grey, difference);
    double max_difference = 0.0;
    cv::minMaxLoc(difference, nullptr, &max_difference, nullptr, nullptr, grey[i].mask);
    EXPECT_LE(max_difference, 1.0) << "frame " << i;
  }
}

TEST(Preprocessor, StagesOffPassFramesThrough) {
  PreprocessorConfig config;
  config.stabilizer_enable = false;
  config.enhancer_enable = false;
  const auto frames = ColourFrames(4);
  const auto out = RunChain(config, frames);
  ASSERT_EQ(out.size(), frames.size());
  for (size_t i = 0; i < out.size(); ++i) {
    cv::Mat grey;
    cv::cvtColor(frames[i], grey, cv::COLOR_BGR2GRAY);
    EXPECT_EQ(cv::norm(out[i].grey, grey, cv::NORM_INF), 0.0);
    EXPECT_FALSE(out[i].undistorted);
    EXPECT_TRUE(out[i].R_virtual_real.isIdentity());
    EXPECT_EQ(cv::countNonZero(out[i].mask), static_cast<int>(grey.total()));
    EXPECT_TRUE(out[i].colour.empty());
  }
}

TEST(Preprocessor, LookaheadDelaysOutput) {
  PreprocessorConfig config;
  config.stabilizer.lookahead_frames = 4;
  const auto camera = testing::TestCamera();
  Preprocessor preprocessor(config, camera, 30.0);
  const auto frames = ColourFrames(6);
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(preprocessor.Push(i / 30.0, frames[i]).has_value());
  const auto first = preprocessor.Push(4 / 30.0, frames[4]);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->index, 0);
  EXPECT_EQ(preprocessor.Flush().size(), 4u);
}

TEST(Preprocessor, BadConfigAndFrames) {
  PreprocessorConfig config;
  config.enhancer.block_size_px = 1;
  EXPECT_THROW(Preprocessor(config, testing::TestCamera(), 30.0), Error);
  config = PreprocessorConfig();
  config.stabilizer_enable = false;
  Preprocessor preprocessor(config, testing::TestCamera(), 30.0);
  try {
    preprocessor.Push(0.0, cv::Mat(100, 100, CV_8U));
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), ("Preprocessor: frame 0 is 100x100, the camera is " + std::to_string(testing::TestCamera().width) +
                           "x" + std::to_string(testing::TestCamera().height)).c_str());
  }
}

}  // namespace
}  // namespace fwslam
