// PreprocessingStage: inline and threaded give the chain's frames, pixel for
// pixel, even when the caller reuses one buffer for every frame; the threaded
// stage releases each frame one push later and rethrows the chain's errors.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/preprocess/preprocessing_stage.h"
#include "synthetic_rotation.h"

namespace fwslam {
namespace {

std::vector<cv::Mat> GreyFrames(int count) {
  testing::JitterSpec spec;
  spec.seconds = count / 30.0;
  return testing::MakeJitterSequence(testing::TestCamera(), spec).images;
}

// The reference: a plain Preprocessor given a fresh buffer per frame.
std::vector<PreprocessedFrame> Reference(const std::vector<cv::Mat>& frames) {
  Preprocessor preprocessor(PreprocessorConfig(), testing::TestCamera(), 30.0);
  std::vector<PreprocessedFrame> out;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (auto frame = preprocessor.Push(i / 30.0, frames[i].clone())) out.push_back(std::move(*frame));
  }
  for (auto& frame : preprocessor.Flush()) out.push_back(std::move(frame));
  return out;
}

// Runs the stage with ONE caller buffer overwritten before every push (as
// cv::VideoCapture::read does); `first_output` gets the push that released
// frame 0.
std::vector<PreprocessedFrame> RunReusingOneBuffer(bool threaded, const std::vector<cv::Mat>& frames,
                                                   int* first_output) {
  PreprocessingStage stage(PreprocessorConfig(), testing::TestCamera(), 30.0, threaded);
  EXPECT_EQ(stage.Threaded(), threaded);
  cv::Mat buffer;
  std::vector<PreprocessedFrame> out;
  *first_output = -1;
  for (size_t i = 0; i < frames.size(); ++i) {
    frames[i].copyTo(buffer);
    double push_ms = -1.0;
    std::optional<PreprocessedFrame> frame = stage.Push(i / 30.0, buffer, &push_ms);
    EXPECT_EQ(push_ms > 0.0, frame.has_value()) << "push " << i;
    if (!frame) continue;
    if (*first_output < 0) *first_output = static_cast<int>(i);
    out.push_back(std::move(*frame));
  }
  for (auto& frame : stage.Flush()) out.push_back(std::move(frame));
  return out;
}

TEST(PreprocessingStage, InlineAndThreadedGiveTheChainsFramesDespiteABufferReused) {
  const auto frames = GreyFrames(14);
  const auto reference = Reference(frames);
  ASSERT_EQ(reference.size(), frames.size());
  const int lookahead = PreprocessorConfig().stabilizer.lookahead_frames;
  for (const bool threaded : {false, true}) {
    int first_output = -1;
    const auto out = RunReusingOneBuffer(threaded, frames, &first_output);
    EXPECT_EQ(first_output, lookahead + (threaded ? 1 : 0)) << "threaded " << threaded;
    ASSERT_EQ(out.size(), reference.size()) << "threaded " << threaded;
    for (size_t i = 0; i < out.size(); ++i) {
      EXPECT_EQ(out[i].index, static_cast<int>(i));
      EXPECT_EQ(cv::norm(out[i].grey, reference[i].grey, cv::NORM_INF), 0.0)
          << "threaded " << threaded << " frame " << i;
      EXPECT_EQ(cv::norm(out[i].mask, reference[i].mask, cv::NORM_INF), 0.0);
      EXPECT_TRUE(out[i].R_virtual_real.isApprox(reference[i].R_virtual_real, 0.0));
    }
  }
}

TEST(PreprocessingStage, BadFrameThrowsInItsOwnPushInBothModes) {
  const auto frames = GreyFrames(3);
  const auto camera = testing::TestCamera();
  for (const bool threaded : {false, true}) {
    PreprocessingStage stage(PreprocessorConfig(), camera, 30.0, threaded);
    double push_ms = 0.0;
    EXPECT_FALSE(stage.Push(0.0, frames[0], &push_ms));
    try {
      stage.Push(1 / 30.0, cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), &push_ms);
      FAIL() << "expected the size error";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), "Preprocessor: frame 1 is 10x10, the camera is " + std::to_string(camera.width) +
                                           "x" + std::to_string(camera.height));
    }
    EXPECT_THROW(stage.Push(2 / 30.0, cv::Mat(), &push_ms), Error);
    EXPECT_THROW(stage.Push(3 / 30.0, cv::Mat(camera.height, camera.width, CV_32F), &push_ms), Error);
    // The stage goes on with good frames.
    EXPECT_FALSE(stage.Push(4 / 30.0, frames[1], &push_ms));
    EXPECT_EQ(stage.Flush().size(), 2u) << "threaded " << threaded;
  }
}

TEST(PreprocessingStage, DestroyedWithFramesInsideStopsCleanly) {
  const auto frames = GreyFrames(6);
  for (const bool threaded : {false, true}) {
    PreprocessingStage stage(PreprocessorConfig(), testing::TestCamera(), 30.0, threaded);
    double push_ms = 0.0;
    for (size_t i = 0; i < frames.size(); ++i) stage.Push(i / 30.0, frames[i], &push_ms);
  }  // No Flush: the destructor must not hang or throw.
  SUCCEED();
}

}  // namespace
}  // namespace fwslam
