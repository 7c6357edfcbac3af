// System-level contracts that need no rendered sequence: settings and
// vocabulary errors, the life cycle (Shutdown joins, is idempotent, forbids
// further frames), the LoopClosing hand-off and featureless input (the TUM writer is io's:
// tests/io/test_trajectory_io.cc).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <vector>

#include "fwslam/core/error.h"
#include "fwslam/slam/system.h"

namespace fwslam {
namespace {

SystemSettings TestSettings(bool deterministic) {
  SystemSettings settings;
  PinholeIntrinsics intrinsics;
  intrinsics.fx = intrinsics.fy = 256;
  intrinsics.cx = 159.5;
  intrinsics.cy = 89.5;
  settings.camera =
      std::make_shared<PinholeRadTanCamera>(intrinsics, PinholeRadTanCamera::Distortion{}, 320, 180);
  settings.fps = 30;
  settings.orb.num_features = 300;
  settings.system.deterministic = deterministic;
  return settings;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SlamSystem, RejectsMissingCameraAndBadOptions) {
  SystemSettings settings = TestSettings(true);
  settings.camera.reset();
  EXPECT_EQ(ErrorOf([&] { System system("", settings); }), "SystemSettings: no camera model");
  settings = TestSettings(true);
  settings.tracking.ref_ratio = 1.5;
  EXPECT_EQ(ErrorOf([&] { System system("", settings); }), "Tracking.refRatio must be in (0, 1]");
  settings = TestSettings(true);
  settings.mapping.queue_capacity = 0;
  EXPECT_EQ(ErrorOf([&] { System system("", settings); }), "LocalMapping.queueCapacity must be > 0");
}

TEST(SlamSystem, RejectsUnreadableVocabulary) {
  EXPECT_EQ(ErrorOf([&] { System system("/nonexistent/ORBvoc.txt", TestSettings(true)); }),
            "/nonexistent/ORBvoc.txt: cannot open vocabulary file");
}

TEST(SlamSystem, RejectsTruncatedVocabularyAndLoadsTheProjectOne) {
  const std::string good = std::string(FWSLAM_SOURCE_DIR) + "/Vocabulary/fw_orb_vocab.bin";
  const std::string truncated = std::string(FWSLAM_TEST_DATA_DIR) + "/truncated_vocab.bin";
  std::filesystem::create_directories(FWSLAM_TEST_DATA_DIR);
  {
    std::ifstream in(good, std::ios::binary);
    std::vector<char> bytes(1000);
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::ofstream(truncated, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  EXPECT_NE(ErrorOf([&] { System system(truncated, TestSettings(true)); }).find(truncated + ": truncated"),
            std::string::npos);
  System system(good, TestSettings(true));
  ASSERT_NE(system.GetVocabulary(), nullptr);
  EXPECT_GT(system.GetVocabulary()->WordCount(), 50000u);
}

TEST(SlamSystem, FeaturelessFramesNeverInitializeAndShutdownJoins) {
  for (const bool deterministic : {true, false}) {
    System system("", TestSettings(deterministic));
    const cv::Mat blank(180, 320, CV_8UC1, cv::Scalar(128));
    int poses = 0;
    for (int i = 0; i < 10; ++i) poses += system.TrackMonocular(blank, i / 30.0).has_value() ? 1 : 0;
    EXPECT_EQ(poses, 0);
    EXPECT_EQ(system.GetTrackingState(), TrackingState::kNotInitialized);
    system.Shutdown();
    system.Shutdown();  // Idempotent.
    EXPECT_TRUE(system.GetTrajectory().empty());
    EXPECT_TRUE(system.GetKeyFrameTrajectory().empty());
    // Every pushed frame left the stabilizer (Flush at Shutdown) and got a record.
    EXPECT_EQ(system.GetTrajectoryRecorder().Size(), 10u);
    ASSERT_EQ(system.GetTrackedFrames().size(), 10u);
    for (size_t i = 0; i < 10; ++i) {
      const TrackedFrame& frame = system.GetTrackedFrames()[i];
      EXPECT_EQ(frame.index, static_cast<int>(i));
      EXPECT_EQ(frame.num_features, 0);
      EXPECT_EQ(frame.num_map_matches, 0);
      EXPECT_FALSE(frame.T_c_w.has_value());
    }
    EXPECT_EQ(ErrorOf([&] { system.TrackMonocular(blank, 1.0); }),
              "System::TrackMonocular: called after Shutdown()");
  }
}

// A frame of the wrong size throws in its own TrackMonocular call, with the
// front-end and extraction inline or in their threads, and the System goes on
// with good frames.
TEST(SlamSystem, WrongSizeFrameThrowsInItsOwnCallAndTheRunGoesOn) {
  for (const bool pipelined : {false, true}) {
    SystemSettings settings = TestSettings(false);
    settings.system.pipeline_preprocessing = pipelined;
    settings.system.pipeline_extraction = pipelined;
    System system("", settings);
    const cv::Mat blank(180, 320, CV_8UC1, cv::Scalar(128));
    system.TrackMonocular(blank, 0.0);
    EXPECT_EQ(ErrorOf([&] { system.TrackMonocular(cv::Mat(90, 160, CV_8UC1, cv::Scalar(0)), 1 / 30.0); }),
              "Preprocessor: frame 1 is 160x90, the camera is 320x180")
        << "pipelined " << pipelined;
    for (int i = 2; i < 6; ++i) system.TrackMonocular(blank, i / 30.0);
    EXPECT_EQ(ErrorOf([&] { system.TrackMonocular(cv::Mat(), 6 / 30.0); }), "Preprocessor: frame 5 is empty")
        << "a rejected frame takes no index";
    system.Shutdown();
    EXPECT_EQ(system.GetTrackedFrames().size(), 5u) << "pipelined " << pipelined;
  }
}

TEST(SlamSystem, LoopClosingDrainsItsQueueBeforeShutdownReturns) {
  LoopClosingOptions options;
  options.queue_capacity = 2;
  LoopClosing loop_closing(options, ORBmatcherOptions{}, /*threaded=*/true);
  for (int i = 0; i < 25; ++i) loop_closing.InsertKeyFrame({});
  loop_closing.Shutdown();
  EXPECT_EQ(loop_closing.NumProcessed(), 25u);
}

TEST(SlamSystem, StateNames) {
  EXPECT_STREQ(ToString(TrackingState::kNotInitialized), "NOT_INITIALIZED");
  EXPECT_STREQ(ToString(TrackingState::kOk), "OK");
  EXPECT_STREQ(ToString(TrackingState::kRecentlyLost), "RECENTLY_LOST");
  EXPECT_STREQ(ToString(TrackingState::kLost), "LOST");
}

}  // namespace
}  // namespace fwslam
