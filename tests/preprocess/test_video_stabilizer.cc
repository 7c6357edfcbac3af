// The stabilizer on synthetic rotating-camera sequences with known jitter.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/preprocess/video_stabilizer.h"
#include "synthetic_rotation.h"

namespace fwslam {
namespace {

using testing::AngleDeg;

struct StabilizedRun {
  testing::JitterSequence seq;
  std::vector<StabilizedFrame> frames;
};

StabilizedRun Stabilize(const testing::JitterSpec& spec, const StabilizerConfig& config = {}) {
  const auto camera = testing::TestCamera();
  StabilizedRun run;
  run.seq = testing::MakeJitterSequence(camera, spec);
  VideoStabilizer stabilizer(config, camera, spec.fps);
  for (size_t i = 0; i < run.seq.images.size(); ++i) {
    auto out = stabilizer.Push(run.seq.times[i], run.seq.images[i]);
    if (out) run.frames.push_back(std::move(*out));
  }
  for (auto& out : stabilizer.Flush()) run.frames.push_back(std::move(out));
  return run;
}

// One 6 s flapping run per frequency, shared by the tests (rendering and
// stabilizing dominate the suite's time).
const StabilizedRun& FlappingRun(double hz) {
  static std::map<double, StabilizedRun> runs;
  auto it = runs.find(hz);
  if (it == runs.end()) {
    testing::JitterSpec spec;
    spec.seconds = 6.0;
    spec.flap_hz = hz;
    it = runs.emplace(hz, Stabilize(spec)).first;
  }
  return it->second;
}

// RMS angle to the smooth path of the real and of the virtual camera, with the
// constant offset between our smooth path and the true one removed (the
// stabilizer's path starts at an arbitrary orientation).
void ResidualJitter(const StabilizedRun& run, int skip, double* before_deg, double* after_deg) {
  double before = 0.0, after = 0.0;
  int n = 0;
  for (const auto& frame : run.frames) {
    if (frame.index < skip) continue;
    const Mat3& smooth = run.seq.R_w_c_smooth[frame.index];
    const Mat3& real = run.seq.R_w_c[frame.index];
    const Mat3 R_w_virtual = real * frame.R_virtual_real.transpose();
    before += std::pow(AngleDeg(smooth, real), 2);
    after += std::pow(AngleDeg(smooth, R_w_virtual), 2);
    ++n;
  }
  *before_deg = std::sqrt(before / n);
  *after_deg = std::sqrt(after / n);
}

class FlappingSequence : public ::testing::TestWithParam<double> {};

TEST_P(FlappingSequence, EstimatesFrequencyAndRemovesJitter) {
  const StabilizedRun& run = FlappingRun(GetParam());
  ASSERT_EQ(run.frames.size(), run.seq.images.size());
  // Frequency within 0.5 Hz of the truth on every frame after a 1.5 s warm-up.
  int checked = 0;
  double worst = 0.0;
  for (const auto& frame : run.frames) {
    if (frame.timestamp < 1.5) continue;
    ASSERT_TRUE(frame.diagnostics.flapping.flapping) << "frame " << frame.index;
    worst = std::max(worst, std::abs(frame.diagnostics.flapping.frequency_hz - run.seq.flap_hz[frame.index]));
    ++checked;
  }
  EXPECT_GT(checked, 125);
  EXPECT_LT(worst, 0.5);
  double before = 0.0, after = 0.0;
  ResidualJitter(run, 0, &before, &after);
  EXPECT_LT(after, 0.3 * before) << "before " << before << " deg, after " << after << " deg";
  std::vector<cv::Mat> raw, stabilized;
  for (const auto& frame : run.frames) stabilized.push_back(frame.image);
  // The raw images are distorted; compare against plain undistortion so the
  // PSNR gain measures stabilization only.
  VirtualCameraWarper warper(testing::TestCamera(), {});
  for (const auto& image : run.seq.images) {
    cv::Mat undistorted, mask;
    warper.Warp(image, Mat3::Identity(), &undistorted, &mask);
    raw.push_back(undistorted);
  }
  const double psnr_before = testing::MeanInterFramePsnr(raw, 0.6);
  const double psnr_after = testing::MeanInterFramePsnr(stabilized, 0.6);
  EXPECT_GT(psnr_after, 1.19 * psnr_before) << psnr_before << " dB -> " << psnr_after << " dB";
  RecordProperty("psnr_before", std::to_string(psnr_before));
  RecordProperty("psnr_after", std::to_string(psnr_after));
  std::cout << GetParam() << " Hz: jitter " << before << " -> " << after << " deg, PSNR " << psnr_before
            << " -> " << psnr_after << " dB, worst frequency error " << worst << " Hz\n";
}

INSTANTIATE_TEST_SUITE_P(Stabilizer, FlappingSequence, ::testing::Values(6.0, 8.0, 10.0));

TEST(Stabilizer, NoJitterNoFlappingNoHarm) {
  testing::JitterSpec spec;
  spec.seconds = 6.0;
  spec.flap_hz = 0.0;
  spec.vibration_amplitude_deg = 0.0;
  const StabilizedRun run = Stabilize(spec);
  double max_correction = 0.0;
  for (const auto& frame : run.frames) {
    EXPECT_FALSE(frame.diagnostics.flapping.flapping) << "frame " << frame.index;
    max_correction = std::max(max_correction, frame.diagnostics.correction_rad.norm() * 180.0 / CV_PI);
  }
  EXPECT_LT(max_correction, 0.05);
}

TEST(Stabilizer, VirtualCameraGeometry) {
  const StabilizedRun& run = FlappingRun(8.0);
  const PinholeIntrinsics K = testing::TestCamera().Intrinsics();
  // A world direction (a point at infinity) projected with the true pose
  // composed with the correction must show the same panorama content in the
  // stabilized frame: compare patches by normalized cross-correlation at the
  // prediction and find the best sub-pixel offset.
  double worst = 0.0;
  for (const auto& frame : run.frames) {
    if (frame.index % 20 != 5) continue;
    const Mat3 R_virtual_w = frame.R_virtual_real * run.seq.R_w_c[frame.index].transpose();
    for (double u : {180.0, 320.0, 460.0}) {
      for (double v : {110.0, 250.0}) {
        const Vec3 d = run.seq.R_w_c[frame.index] * K.Unproject(Vec2(u, v));  // World direction.
        const Vec3 p_v = R_virtual_w * d;
        const Vec2 predicted = K.Project(p_v);
        const Vec2 in_pano = run.seq.reference.Project(d);
        constexpr int kHalf = 12, kSearch = 4;
        cv::Mat templ;
        cv::getRectSubPix(run.seq.panorama, cv::Size(2 * kHalf + 1, 2 * kHalf + 1),
                          cv::Point2f(in_pano.x(), in_pano.y()), templ);
        cv::Mat search;
        cv::getRectSubPix(frame.image, cv::Size(2 * (kHalf + kSearch) + 1, 2 * (kHalf + kSearch) + 1),
                          cv::Point2f(predicted.x(), predicted.y()), search);
        cv::Mat score;
        cv::matchTemplate(search, templ, score, cv::TM_CCOEFF_NORMED);
        cv::Point best;
        cv::minMaxLoc(score, nullptr, nullptr, nullptr, &best);
        ASSERT_GT(best.x, 0);
        ASSERT_GT(best.y, 0);
        ASSERT_LT(best.x, score.cols - 1);
        ASSERT_LT(best.y, score.rows - 1);
        auto refine = [](float a, float b, float c) { return 0.5f * (a - c) / (a - 2 * b + c); };
        const double dx = best.x - kSearch + refine(score.at<float>(best.y, best.x - 1), score.at<float>(best.y, best.x),
                                                    score.at<float>(best.y, best.x + 1));
        const double dy = best.y - kSearch + refine(score.at<float>(best.y - 1, best.x), score.at<float>(best.y, best.x),
                                                    score.at<float>(best.y + 1, best.x));
        worst = std::max(worst, std::hypot(dx, dy));
      }
    }
  }
  EXPECT_LT(worst, 1.0);
}

TEST(Stabilizer, RejectsBadFrames) {
  const auto camera = testing::TestCamera();
  VideoStabilizer stabilizer({}, camera, 30.0);
  stabilizer.Push(0.0, cv::Mat(360, 640, CV_8U, cv::Scalar(100)));
  try {
    stabilizer.Push(0.033, cv::Mat(300, 640, CV_8U, cv::Scalar(100)));
    FAIL() << "size change accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "VideoStabilizer: frame 1 is 640x300, the camera is 640x360");
  }
  try {
    stabilizer.Push(0.066, cv::Mat());
    FAIL() << "empty image accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "VideoStabilizer: frame 1 is empty");
  }
  StabilizerConfig bad;
  bad.lookahead_frames = -1;
  try {
    VideoStabilizer invalid(bad, camera, 30.0);
    FAIL() << "bad config accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "StabilizerConfig: lookahead_frames must be >= 0");
  }
}

}  // namespace
}  // namespace fwslam
