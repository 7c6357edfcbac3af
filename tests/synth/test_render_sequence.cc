#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <GeographicLib/LocalCartesian.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fwslam/io/trajectory_io.h"
#include "fwslam/synth/render_sequence.h"

namespace fwslam {
namespace {

std::vector<std::vector<double>> ReadCsv(const std::string& path, std::string* header) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header->empty()) {
      *header = line;
      continue;
    }
    std::vector<double> row;
    std::stringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

class RenderSequenceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    options_ = new SynthOptions();
    options_->preset = "circle";
    options_->width = 160, options_->height = 96;
    options_->seconds = 2.0;
    options_->ground_margin_m = 40.0;
    options_->seed = 21;
    dir_ = new std::string(std::string(FWSLAM_TEST_DATA_DIR) + "/synth_unit_sequence");
    std::filesystem::remove_all(*dir_);
    summary_ = RenderSequence(*options_, *dir_);
  }
  static void TearDownTestSuite() {
    delete options_;
    delete dir_;
  }
  static SynthOptions* options_;
  static std::string* dir_;
  static SequenceSummary summary_;
};
SynthOptions* RenderSequenceTest::options_ = nullptr;
std::string* RenderSequenceTest::dir_ = nullptr;
SequenceSummary RenderSequenceTest::summary_;

TEST_F(RenderSequenceTest, WritesImagesAndTimes) {
  ASSERT_EQ(summary_.num_frames, 60);
  std::ifstream times(*dir_ + "/times.txt");
  std::ifstream rgb(*dir_ + "/rgb.txt");
  std::string line;
  int count = 0;
  while (std::getline(times, line)) {
    EXPECT_NEAR(std::stod(line), count / 30.0, 1e-9);
    ++count;
  }
  EXPECT_EQ(count, 60);
  int listed = 0;
  while (std::getline(rgb, line)) {
    if (line[0] == '#') continue;
    std::stringstream s(line);
    double t;
    std::string name;
    s >> t >> name;
    char expected[32];
    std::snprintf(expected, sizeof(expected), "images/%06d.png", listed);
    EXPECT_EQ(name, expected);
    EXPECT_NEAR(t, listed / 30.0, 1e-9);
    ++listed;
  }
  EXPECT_EQ(listed, 60);
  const cv::Mat last = cv::imread(*dir_ + "/images/000059.png", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(last.empty());
  EXPECT_EQ(last.size(), cv::Size(160, 96));
  EXPECT_EQ(last.type(), CV_8UC3);
  // The written image is the library's frame.
  const SynthRenderer renderer(*options_);
  EXPECT_EQ(cv::norm(last, renderer.RenderFrame(59), cv::NORM_INF), 0.0);
}

TEST_F(RenderSequenceTest, GroundTruthAndJitterAgreeWithTheLibrary) {
  const SynthTrajectory trajectory(*options_);
  const auto truth = ReadTumTrajectory(*dir_ + "/groundtruth.txt");
  const auto smooth = ReadTumTrajectory(*dir_ + "/groundtruth_smooth.txt");
  ASSERT_EQ(truth.size(), 60u);
  ASSERT_EQ(smooth.size(), 60u);
  std::string header;
  const auto jitter = ReadCsv(*dir_ + "/jitter.csv", &header);
  EXPECT_EQ(header, "timestamp,flap_rx,flap_ry,flap_rz,vib_rx,vib_ry,vib_rz,tx,ty,tz");
  ASSERT_EQ(jitter.size(), 60u);
  for (int i = 0; i < 60; ++i) {
    const double t = i / 30.0;
    EXPECT_EQ(truth[i].timestamp, t);
    EXPECT_LT((truth[i].T_w_c.translation() - trajectory.TruePose(t).translation()).norm(), 1e-12);
    EXPECT_LT((truth[i].T_w_c.linear() - trajectory.TruePose(t).linear()).norm(), 1e-12);
    EXPECT_LT((smooth[i].T_w_c.matrix() - trajectory.SmoothPose(t).matrix()).norm(), 1e-12);
    // The documented composition rebuilds the true pose from the smooth one.
    const auto& row = jitter[i];
    ASSERT_EQ(row.size(), 10u);
    EXPECT_EQ(row[0], t);
    const Mat3 R = smooth[i].T_w_c.linear() * ExpSO3(Vec3(row[1], row[2], row[3])) * ExpSO3(Vec3(row[4], row[5], row[6]));
    const Vec3 p = smooth[i].T_w_c.translation() + smooth[i].T_w_c.linear() * Vec3(row[7], row[8], row[9]);
    EXPECT_LT((R - truth[i].T_w_c.linear()).norm(), 1e-12);
    EXPECT_LT((p - truth[i].T_w_c.translation()).norm(), 1e-12);
  }
}

TEST_F(RenderSequenceTest, MetaAndCameraFiles) {
  const SynthTrajectory trajectory(*options_);
  cv::FileStorage meta(*dir_ + "/meta.json", cv::FileStorage::READ);
  ASSERT_TRUE(meta.isOpened());
  EXPECT_EQ(static_cast<std::string>(meta["preset"]), "circle");
  EXPECT_EQ(static_cast<int>(meta["num_frames"]), 60);
  EXPECT_DOUBLE_EQ(static_cast<double>(meta["duration_s"]), 2.0);
  EXPECT_DOUBLE_EQ(static_cast<double>(meta["path_length_m"]), trajectory.PathLength());
  std::vector<double> flap;
  meta["flap_frequency_hz"] >> flap;
  ASSERT_EQ(flap.size(), 60u);
  double mean = 0;
  for (int i = 0; i < 60; ++i) {
    EXPECT_DOUBLE_EQ(flap[i], trajectory.FlapFrequency(i / 30.0));
    mean += flap[i] / 60;
  }
  EXPECT_NEAR(static_cast<double>(meta["flap_frequency_mean_hz"]), mean, 1e-12);
  EXPECT_EQ(static_cast<int>(meta["jitter_enabled"]), 1);

  cv::FileStorage camera(*dir_ + "/camera.yaml", cv::FileStorage::READ);
  ASSERT_TRUE(camera.isOpened());
  EXPECT_EQ(static_cast<std::string>(camera["Camera.type"]), "PinHole");
  EXPECT_DOUBLE_EQ(static_cast<double>(camera["Camera.fx"]), 128.0);
  EXPECT_DOUBLE_EQ(static_cast<double>(camera["Camera.cx"]), 79.5);
  EXPECT_DOUBLE_EQ(static_cast<double>(camera["Camera.k1"]), options_->k1);
  EXPECT_EQ(static_cast<int>(camera["Camera.width"]), 160);
  EXPECT_EQ(static_cast<int>(camera["Camera.height"]), 96);
  EXPECT_EQ(static_cast<int>(camera["ORBextractor.nFeatures"]), 1000);
}

// GPS: 10 Hz fixes whose error against the true position is metre-level and
// correlated in time (Gauss-Markov), not white.
TEST_F(RenderSequenceTest, GpsIsNoisyTruthThroughLocalCartesian) {
  const SynthTrajectory trajectory(*options_);
  std::string header;
  const auto rows = ReadCsv(*dir_ + "/gps.csv", &header);
  EXPECT_EQ(header, "timestamp,latitude,longitude,altitude");
  ASSERT_EQ(rows.size(), 20u);  // 0.0 .. 1.9 s (the last frame is at 59/30 s)
  const GeographicLib::LocalCartesian origin(options_->gps_origin_lat_deg, options_->gps_origin_lon_deg,
                                             options_->gps_origin_alt_m);
  double max_error = 0, max_step = 0;
  Vec3 previous = Vec3::Zero();
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_NEAR(rows[k][0], 0.1 * k, 1e-9);
    double x, y, z;
    origin.Forward(rows[k][1], rows[k][2], rows[k][3], x, y, z);
    const Vec3 error = Vec3(x, y, z) - trajectory.TruePose(rows[k][0]).translation();
    max_error = std::max(max_error, error.norm());
    if (k > 0) max_step = std::max(max_step, (error - previous).norm());
    previous = error;
  }
  EXPECT_GT(max_error, 0.2);
  EXPECT_LT(max_error, 12.0);
  EXPECT_LT(max_step, 3.5);
}

}  // namespace
}  // namespace fwslam
