// The stabilizer on fw_synth sequences (3D scene, forward flight, heave,
// flapping harmonics, motor vibration, motion blur, noise), rendered by the
// CTest fixtures of tests/sequences.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/preprocess/contrast_enhancer.h"
#include "fwslam/preprocess/video_stabilizer.h"
#include "rendered_sequence.h"
#include "stabilizer_residual.h"
#include "synthetic_rotation.h"

namespace fwslam {
namespace {


struct SequenceRun {
  testing::RenderedSequence seq;
  std::vector<StabilizedFrame> frames;
  std::vector<cv::Mat> undistorted;  ///< The input, plainly undistorted ("before").
};

const SequenceRun& Stabilized(const std::string& name) {
  static std::map<std::string, SequenceRun> runs;
  auto it = runs.find(name);
  if (it != runs.end()) return it->second;
  SequenceRun run;
  run.seq = testing::LoadRenderedSequence(std::string(FWSLAM_TEST_DATA_DIR) + "/" + name);
  VideoStabilizer stabilizer({}, *run.seq.camera, run.seq.fps);
  VirtualCameraWarper undistort(*run.seq.camera, {});
  for (size_t i = 0; i < run.seq.image_paths.size(); ++i) {
    const cv::Mat image = cv::imread(run.seq.image_paths[i], cv::IMREAD_GRAYSCALE);
    if (image.empty()) throw Error(run.seq.image_paths[i] + ": cannot be read");
    cv::Mat plain, mask;
    undistort.Warp(image, Mat3::Identity(), &plain, &mask);
    run.undistorted.push_back(plain);
    if (auto out = stabilizer.Push(run.seq.times[i], image)) run.frames.push_back(std::move(*out));
  }
  for (auto& out : stabilizer.Flush()) run.frames.push_back(std::move(out));
  return runs.emplace(name, std::move(run)).first->second;
}

// RMS angle (deg) of the real and the virtual camera to the jitter-free path.
void Residuals(const SequenceRun& run, double* before, double* after) {
  const testing::JitterResidual residual = testing::MeasureResidual(run.seq, run.frames);
  *before = residual.before_deg;
  *after = residual.after_deg;
}

class FlappingSequence : public ::testing::TestWithParam<std::string> {};

TEST_P(FlappingSequence, FrequencyJitterAndPsnr) {
  const SequenceRun& run = Stabilized(GetParam());
  ASSERT_EQ(run.frames.size(), run.seq.image_paths.size());
  ASSERT_TRUE(run.seq.jitter);
  double worst = 0.0;
  int checked = 0;
  for (const auto& frame : run.frames) {
    if (frame.timestamp < 1.5) continue;
    ASSERT_TRUE(frame.diagnostics.flapping.flapping) << "frame " << frame.index;
    worst = std::max(worst, std::abs(frame.diagnostics.flapping.frequency_hz - run.seq.flap_hz[frame.index]));
    ++checked;
  }
  EXPECT_GT(checked, 200);
  EXPECT_LT(worst, 0.5);
  double before = 0.0, after = 0.0;
  Residuals(run, &before, &after);
  EXPECT_LT(after, 0.3 * before);
  std::vector<cv::Mat> stabilized;
  for (const auto& frame : run.frames) stabilized.push_back(frame.image);
  const double psnr_before = testing::MeanInterFramePsnr(run.undistorted, 0.6);
  const double psnr_after = testing::MeanInterFramePsnr(stabilized, 0.6);
  // The paper's stabilizer gains 17-19 %; ours must do better.
  EXPECT_GT(psnr_after, 1.19 * psnr_before);
  std::cout << GetParam() << ": worst frequency error " << worst << " Hz, jitter " << before << " -> " << after
            << " deg, PSNR " << psnr_before << " -> " << psnr_after << " dB ("
            << 100.0 * (psnr_after / psnr_before - 1.0) << " %)\n";
}

// sharp_flap8 is the turning fixture: a 110 deg sharp turn (up to 39 deg/s)
// under 8 Hz flapping; the path filter must keep the turn and remove the jitter.
INSTANTIATE_TEST_SUITE_P(Rendered, FlappingSequence,
                         ::testing::Values("straight_flap6", "straight_flap8", "straight_flap10", "sharp_flap8"));

TEST(RenderedResidual, SharpTurnLeavesLittleOfTheJitter) {
  // fw_synth's look: 110 deg turn under 8 Hz flapping. The path filter alone
  // left 5.6 % here; with the flapping harmonics removed first, 2.9 %.
  const testing::RenderedSequence seq =
      testing::LoadRenderedSequence(std::string(FWSLAM_TEST_DATA_DIR) + "/sharp_flap8");
  StabilizerConfig with_harmonics;
  with_harmonics.harmonics.harmonics = 2;
  const testing::StabilizedRun run = testing::RunStabilizer(seq, with_harmonics);
  const testing::JitterResidual residual = testing::MeasureResidual(seq, run.frames);
  std::cout << "sharp_flap8: residual " << 100.0 * residual.Fraction() << " % of the jitter\n";
  EXPECT_LT(residual.Fraction(), 0.035);
}

TEST(RenderedResidual, WideLensDriftingFlapLeavesLittleOfTheJitter) {
  // Another look (wide distorted lens, lower flight over denser buildings,
  // 6-10 Hz drifting within 6 s): the filter alone left 11.4 % of the
  // jitter; with the harmonics 6.0 % over the flight, 5.2 % after its first
  // second, where the first frames have almost no look-ahead and no
  // frequency estimate yet.
  const testing::RenderedSequence seq =
      testing::LoadRenderedSequence(std::string(FWSLAM_TEST_DATA_DIR) + "/wide_lens_drift");
  StabilizerConfig without_harmonics, with_harmonics;
  without_harmonics.harmonics.harmonics = 0;
  with_harmonics.harmonics.harmonics = 2;
  const testing::StabilizedRun run = testing::RunStabilizer(seq, with_harmonics);
  const testing::StabilizedRun filter_only = testing::RunStabilizer(seq, without_harmonics);
  ASSERT_EQ(run.frames.size(), seq.image_paths.size());
  const testing::JitterResidual all = testing::MeasureResidual(seq, run.frames);
  const testing::JitterResidual settled = testing::MeasureResidual(seq, run.frames, 1.0);
  const testing::JitterResidual before = testing::MeasureResidual(seq, filter_only.frames);
  std::cout << "wide_lens_drift: residual " << 100.0 * all.Fraction() << " % (from 1 s on "
            << 100.0 * settled.Fraction() << " %), path filter alone " << 100.0 * before.Fraction() << " %\n";
  EXPECT_LT(all.Fraction(), 0.065);
  EXPECT_LT(settled.Fraction(), 0.055);
  EXPECT_LT(all.Fraction(), 0.6 * before.Fraction());
}

class InterFrameRotation : public ::testing::TestWithParam<std::string> {};

TEST_P(InterFrameRotation, MatchesGroundTruth) {
  // The real camera's measured rotation previous -> current frame (the
  // tracker's rotation prior) against the ground truth R_c_w(t) R_w_c(t-1).
  const SequenceRun& run = Stabilized(GetParam());
  ASSERT_EQ(run.frames.size(), run.seq.image_paths.size());
  EXPECT_FALSE(run.frames[0].diagnostics.rotation_valid);
  EXPECT_TRUE(run.frames[0].diagnostics.R_cur_prev.isApprox(Mat3::Identity()));
  double sum_error = 0.0, sum_rotation = 0.0, worst = 0.0;
  int valid = 0;
  for (size_t i = 1; i < run.frames.size(); ++i) {
    const StabilizerDiagnostics& d = run.frames[i].diagnostics;
    if (!d.rotation_valid) continue;
    ++valid;
    const Mat3 R_cur_prev_true = run.seq.T_w_c[i].linear().transpose() * run.seq.T_w_c[i - 1].linear();
    const double error = testing::AngleDeg(d.R_cur_prev, R_cur_prev_true);
    sum_error += error * error;
    sum_rotation += std::pow(testing::AngleDeg(R_cur_prev_true, Mat3::Identity()), 2);
    worst = std::max(worst, error);
  }
  const double rms_error = std::sqrt(sum_error / valid), rms_rotation = std::sqrt(sum_rotation / valid);
  std::cout << GetParam() << ": inter-frame rotation RMS " << rms_rotation << " deg, error RMS " << rms_error
            << " deg, worst " << worst << " deg, " << valid << " valid fits\n";
  EXPECT_EQ(valid, static_cast<int>(run.frames.size()) - 1);
  EXPECT_LT(rms_error, 0.1 * rms_rotation);
  EXPECT_LT(worst, 0.2 * rms_rotation);
}

INSTANTIATE_TEST_SUITE_P(Rendered, InterFrameRotation, ::testing::Values("straight_flap8", "sharp_flap8"));

TEST(RenderedClean, NoFlappingAndNearZeroCorrection) {
  const SequenceRun& run = Stabilized("straight_clean");
  ASSERT_FALSE(run.seq.jitter);
  double max_correction = 0.0;
  int flapping = 0;
  for (const auto& frame : run.frames) {
    flapping += frame.diagnostics.flapping.flapping ? 1 : 0;
    max_correction = std::max(max_correction, frame.diagnostics.correction_rad.norm() * kRadToDeg);
  }
  EXPECT_EQ(flapping, 0);
  EXPECT_LT(max_correction, 0.1);
}

TEST(RenderedGeometry, GroundTruthPointLandsWhereTheStabilizedImageShowsIt) {
  // A scene point seen at pixel p in the REAL frame (from the ground-truth
  // pose and lens) is found, by patch matching against the plain undistorted
  // frame, within 1 px of its projection through the virtual camera
  // (ground-truth pose composed with the correction).
  const SequenceRun& run = Stabilized("straight_flap8");
  const auto& camera = *run.seq.camera;
  const PinholeIntrinsics& K = camera.Intrinsics();
  double worst = 0.0;
  int checked = 0;
  for (const auto& frame : run.frames) {
    if (frame.index % 25 != 10) continue;
    // Any 3D point along the ray works for a pure rotation about the centre;
    // take the ray of an undistorted pixel of the real camera.
    for (double u : {200.0, 320.0, 440.0}) {
      for (double v : {120.0, 240.0}) {
        const Vec3 p_real = K.Unproject(Vec2(u, v)) * 20.0;  // 20 m along the ray.
        const Vec3 p_w = run.seq.T_w_c[frame.index] * p_real;
        const SE3 T_w_virtual = run.seq.T_w_c[frame.index] *
                                MakeSE3(Quat(frame.R_virtual_real.transpose()), Vec3::Zero());
        const Vec2 predicted = K.Project(T_w_virtual.inverse() * p_w);
        constexpr int kHalf = 10, kSearch = 3;
        cv::Mat templ, search;
        cv::getRectSubPix(run.undistorted[frame.index], cv::Size(2 * kHalf + 1, 2 * kHalf + 1),
                          cv::Point2f(u, v), templ);
        cv::getRectSubPix(frame.image, cv::Size(2 * (kHalf + kSearch) + 1, 2 * (kHalf + kSearch) + 1),
                          cv::Point2f(predicted.x(), predicted.y()), search);
        cv::Mat score;
        cv::matchTemplate(search, templ, score, cv::TM_CCOEFF_NORMED);
        double best_score = 0.0;
        cv::Point best;
        cv::minMaxLoc(score, nullptr, &best_score, nullptr, &best);
        if (best_score < 0.8) continue;  // Textureless patch: nothing to locate.
        ASSERT_TRUE(best.x > 0 && best.y > 0 && best.x < score.cols - 1 && best.y < score.rows - 1)
            << "frame " << frame.index << " at " << u << "," << v;
        auto refine = [&](const cv::Point& a, const cv::Point& c) {
          const float l = score.at<float>(a), m = score.at<float>(best), r = score.at<float>(c);
          return 0.5 * (l - r) / (l - 2 * m + r);
        };
        const double dx = best.x - kSearch + refine(best - cv::Point(1, 0), best + cv::Point(1, 0));
        const double dy = best.y - kSearch + refine(best - cv::Point(0, 1), best + cv::Point(0, 1));
        worst = std::max(worst, std::hypot(dx, dy));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 30);
  EXPECT_LT(worst, 1.0);
}

TEST(RenderedEnhancer, DarkLowContrastFrameGainsFastCorners) {
  // A rendered frame under a dark, flat exposure (a quarter of the light).
  const testing::RenderedSequence seq =
      testing::LoadRenderedSequence(std::string(FWSLAM_TEST_DATA_DIR) + "/straight_clean");
  const cv::Mat frame = cv::imread(seq.image_paths[150], cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(frame.empty());
  cv::Mat dark;
  frame.convertTo(dark, CV_8U, 0.25, 4.0);
  const cv::Mat enhanced = ContrastEnhancer({}).EnhanceGrey(dark);
  auto stats = [](const cv::Mat& grey, int* cells) {
    std::vector<cv::KeyPoint> keypoints;
    cv::FAST(grey, keypoints, 20, true);  // ORB-SLAM3's initial FAST threshold.
    constexpr int kCell = 40;
    std::set<int> covered;
    for (const auto& k : keypoints) covered.insert(static_cast<int>(k.pt.y) / kCell * 100 + static_cast<int>(k.pt.x) / kCell);
    *cells = static_cast<int>(covered.size());
    return keypoints.size();
  };
  int cells_before = 0, cells_after = 0;
  const size_t before = stats(dark, &cells_before), after = stats(enhanced, &cells_after);
  const double saturated = static_cast<double>(cv::countNonZero(enhanced == 0) + cv::countNonZero(enhanced == 255)) /
                           enhanced.total();
  std::cout << "dark rendered frame: FAST " << before << " -> " << after << ", cells " << cells_before << " -> "
            << cells_after << ", saturated " << saturated << "\n";
  EXPECT_GT(after, 3 * before + 50);
  EXPECT_GT(cells_after, cells_before + 10);
  EXPECT_LT(saturated, 0.02);
}

}  // namespace
}  // namespace fwslam
