// fw_stabilize end to end on a small synthetic folder, and its bad-input
// behaviour: one line naming the file or key, exit code 1, no crash.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "synthetic_rotation.h"

namespace fwslam {
namespace {

namespace fs = std::filesystem;

const std::string kRoot = std::string(FWSLAM_TEST_DATA_DIR) + "/fw_stabilize";

std::string Settings(const std::string& name, const std::string& extra) {
  fs::create_directories(kRoot);
  const std::string path = kRoot + "/" + name;
  const auto camera = testing::TestCamera(160, 96);
  const PinholeIntrinsics& K = camera.Intrinsics();
  std::ofstream(path) << "%YAML:1.0\nCamera.type: \"PinHole\"\nCamera.fx: " << K.fx << "\nCamera.fy: " << K.fy
                      << "\nCamera.cx: " << K.cx << "\nCamera.cy: " << K.cy
                      << "\nCamera.k1: -0.12\nCamera.k2: 0.04\nCamera.p1: 0.0008\nCamera.p2: -0.0005\n"
                         "Camera.width: 160\nCamera.height: 96\nCamera.fps: 30\n"
                      << extra;
  return path;
}

// A sequence folder of `count` jittered frames; `mutate` may spoil some.
std::string Sequence(const std::string& name, int count) {
  const std::string dir = kRoot + "/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir + "/images");
  testing::JitterSpec spec;
  spec.seconds = count / 30.0;
  const auto seq = testing::MakeJitterSequence(testing::TestCamera(160, 96), spec);
  std::ofstream times(dir + "/times.txt");
  for (int i = 0; i < count; ++i) {
    char file[32];
    std::snprintf(file, sizeof(file), "/images/%06d.png", i);
    cv::imwrite(dir + file, seq.images[i]);
    times << seq.times[i] << "\n";
  }
  return dir;
}

struct Result {
  int code = 0;
  std::string out, err;
};

Result RunTool(const std::string& args) {
  const std::string out = kRoot + "/stdout.txt", err = kRoot + "/stderr.txt";
  const std::string command = std::string(FWSLAM_BIN_DIR) + "/fw_stabilize " + args + " > " + out + " 2> " + err;
  Result result;
  const int status = std::system(command.c_str());
  result.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::stringstream o, e;
  o << std::ifstream(out).rdbuf();
  e << std::ifstream(err).rdbuf();
  result.out = o.str();
  result.err = e.str();
  return result;
}

TEST(FwStabilize, WritesImagesAndReport) {
  const std::string settings = Settings("good.yaml", "");
  const std::string seq = Sequence("good", 45);
  const std::string out = kRoot + "/good_out";
  fs::remove_all(out);
  const Result r = RunTool(settings + " " + seq + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("mean inter-frame PSNR"), std::string::npos) << r.out;
  int images = 0;
  for (const auto& entry : fs::directory_iterator(out + "/images")) images += entry.path().extension() == ".png";
  EXPECT_EQ(images, 45);
  cv::FileStorage report(out + "/stabilization.json", cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
  ASSERT_TRUE(report.isOpened());
  EXPECT_EQ(static_cast<int>(report["frames"].real()), 45);
  EXPECT_GT(report["psnr"]["after_db"].real(), report["psnr"]["before_db"].real());
  EXPECT_EQ(report["per_frame"].size(), 45u);
  EXPECT_EQ(report["flapping_hz"].size(), 45u);
  EXPECT_GT(report["per_frame"][40]["times_ms"]["flow"].real(), 0.0);
}

TEST(FwStabilize, EmptyFolder) {
  const std::string settings = Settings("empty.yaml", "");
  const std::string dir = kRoot + "/empty";
  fs::remove_all(dir);
  fs::create_directories(dir + "/images");
  const Result r = RunTool(settings + " " + dir + " --out " + kRoot + "/empty_out");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, dir + "/images: no images found\n");
}

TEST(FwStabilize, UnreadableImage) {
  const std::string settings = Settings("unreadable.yaml", "");
  const std::string seq = Sequence("unreadable", 8);
  std::ofstream(seq + "/images/000004.png") << "not a png";
  const Result r = RunTool(settings + " " + seq + " --out " + kRoot + "/unreadable_out");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(seq + "/images/000004.png"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(FwStabilize, SizeChangeMidSequence) {
  const std::string settings = Settings("size.yaml", "");
  const std::string seq = Sequence("size", 8);
  cv::imwrite(seq + "/images/000005.png", cv::Mat(80, 120, CV_8U, cv::Scalar(90)));
  const Result r = RunTool(settings + " " + seq + " --out " + kRoot + "/size_out");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, seq + "/images/000005.png: size 120x80 differs from the first frame's 160x96\n");
}

TEST(FwStabilize, BadAndMissingSettings) {
  const std::string seq = Sequence("settings", 4);
  {
    const std::string settings = Settings("bad.yaml", "Stabilizer.lookahead_frames: -2\nEnhancer.beta: 0.5\n");
    const Result r = RunTool(settings + " " + seq + " --out " + kRoot + "/bad_out");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err, settings + ": key 'Stabilizer.lookahead_frames': value -2 must be in [0, 60]; "
                                "key 'Enhancer.beta': value 0.5 must be in [1, 100]\n");
  }
  {
    const std::string settings = kRoot + "/missing_fx.yaml";
    std::ofstream(settings) << "%YAML:1.0\nCamera.type: \"PinHole\"\nCamera.fy: 100\nCamera.cx: 80\n"
                               "Camera.cy: 48\nCamera.width: 160\nCamera.height: 96\nCamera.fps: 30\n";
    const Result r = RunTool(settings + " " + seq + " --out " + kRoot + "/missing_out");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find(settings), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("key 'Camera.fx': required key is missing"), std::string::npos) << r.err;
  }
  {
    const Result r = RunTool(kRoot + "/no_such.yaml " + seq + " --out " + kRoot + "/x");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find(kRoot + "/no_such.yaml"), std::string::npos) << r.err;
  }
  {
    const Result r = RunTool(kRoot + "/bad.yaml " + seq);
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err, "fw_stabilize: usage: fw_stabilize SETTINGS SEQUENCE --out DIR [--save grey|colour|none] "
                     "[--crop FRACTION]\n");
  }
}

}  // namespace
}  // namespace fwslam
