// mono_fw's inputs. Bad input: every case exits non-zero with exactly one
// line on stderr that names the file at fault and the problem (no crash, no
// usage dump); a bad command line exits 2 with the usage text. The two other
// sequence kinds run: a video file (timestamps from the container) and a plain
// folder of images (timestamps from Camera.fps). Inputs are built here (small
// images, copies of the repository's settings and vocabulary), so no rendered
// sequence is needed; SLAM does not initialize on them and need not.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "app_test_helpers.h"

namespace fwslam::test {
namespace {

namespace fs = std::filesystem;

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

std::string SettingsPath() { return std::string(FWSLAM_SOURCE_DIR) + "/config/fw_synth_640x360.yaml"; }

/// A sequence folder of `images` grey 640x360 PNGs (or `width` x `height`) and
/// `times` lines in times.txt (none when negative).
std::string MakeSequence(const std::string& dir, int images, int times, int width = 640, int height = 360) {
  fs::create_directories(dir + "/images");
  for (int i = 0; i < images; ++i) {
    cv::Mat image(height, width, CV_8UC1, cv::Scalar(16 * i));
    char name[32];
    std::snprintf(name, sizeof(name), "/images/%06d.png", i);
    cv::imwrite(dir + name, image);
  }
  if (times >= 0) {
    std::string text;
    for (int i = 0; i < times; ++i) text += std::to_string(i / 30.0) + "\n";
    WriteText(dir + "/times.txt", text);
  }
  return dir;
}

class MonoFwInputs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshDir(std::string("inputs_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    sequence_ = MakeSequence(dir_ + "/seq", 3, 3);
  }

  /// Runs mono_fw, expects `exit_code` and one stderr line "mono_fw: <message>".
  void ExpectError(const std::vector<std::string>& args, int exit_code, const std::string& message) {
    const CommandResult result = RunCommand(MonoFwCommand(args), dir_);
    EXPECT_EQ(result.exit_code, exit_code) << result.err;
    EXPECT_EQ(result.err, "mono_fw: " + message + "\n");
    EXPECT_EQ(result.out, "");
  }

  std::string dir_;
  std::string sequence_;
};

TEST_F(MonoFwInputs, MissingVocabulary) {
  const std::string vocabulary = dir_ + "/missing.bin";
  ExpectError({vocabulary, SettingsPath(), sequence_, "--out", dir_ + "/out"}, kExitFailure,
              vocabulary + ": cannot open vocabulary file");
}

TEST_F(MonoFwInputs, VocabularyPathIsAFolder) {
  const std::string folder = dir_ + "/a_folder";
  fs::create_directories(folder);
  ExpectError({folder, SettingsPath(), sequence_, "--out", dir_ + "/out"}, kExitFailure,
              folder + ": not a regular file");
}

TEST_F(MonoFwInputs, TruncatedVocabulary) {
  const std::string vocabulary = dir_ + "/truncated.bin";
  const std::string bytes = ReadText(VocabularyPath());
  ASSERT_GT(bytes.size(), 100000u);
  WriteText(vocabulary, bytes.substr(0, bytes.size() / 2));
  const CommandResult result =
      RunCommand(MonoFwCommand({vocabulary, SettingsPath(), sequence_, "--out", dir_ + "/out"}), dir_);
  EXPECT_EQ(result.exit_code, kExitFailure);
  EXPECT_EQ(result.err.rfind("mono_fw: " + vocabulary + ": truncated", 0), 0u) << result.err;
  EXPECT_EQ(CountLines(result.err), 1) << result.err;
}

TEST_F(MonoFwInputs, MissingSettings) {
  const std::string settings = dir_ + "/missing.yaml";
  ExpectError({VocabularyPath(), settings, sequence_, "--out", dir_ + "/out"}, kExitFailure,
              settings + ": cannot open settings file");
}

TEST_F(MonoFwInputs, BadKeyValuesAreAllNamed) {
  std::string text = ReadText(SettingsPath());
  text.replace(text.find("Camera.fx: 512.0"), 16, "Camera.fx: -5.0");
  text.replace(text.find("ORBextractor.nFeatures: 1000"), 28, "ORBextractor.nFeatures: many");
  const std::string settings = dir_ + "/bad.yaml";
  WriteText(settings, text);
  ExpectError({VocabularyPath(), settings, sequence_, "--out", dir_ + "/out"}, kExitFailure,
              settings + ": key 'Camera.fx': value -5 must be in [1, 1e+06]; "
                         "key 'ORBextractor.nFeatures': expected an integer");
}

TEST_F(MonoFwInputs, EmptyFolder) {
  const std::string empty = dir_ + "/empty";
  fs::create_directories(empty);
  ExpectError({VocabularyPath(), SettingsPath(), empty, "--out", dir_ + "/out"}, kExitFailure,
              empty + ": no images found (nor an images/ folder)");
}

TEST_F(MonoFwInputs, TimesCountMismatch) {
  const std::string sequence = MakeSequence(dir_ + "/mismatch", 3, 2);
  ExpectError({VocabularyPath(), SettingsPath(), sequence, "--out", dir_ + "/out"}, kExitFailure,
              sequence + "/times.txt: 2 timestamps for 3 images in " + sequence + "/images");
}

TEST_F(MonoFwInputs, MissingSequence) {
  const std::string sequence = dir_ + "/nowhere";
  ExpectError({VocabularyPath(), SettingsPath(), sequence, "--out", dir_ + "/out"}, kExitFailure,
              sequence + ": no such file or folder");
}

TEST_F(MonoFwInputs, UnreadableVideo) {
  const std::string video = dir_ + "/broken.mp4";
  WriteText(video, std::string(4096, 'x'));
  ExpectError({VocabularyPath(), SettingsPath(), video, "--out", dir_ + "/out"}, kExitFailure,
              video + ": cannot open as a video (unknown format or codec)");
}

TEST_F(MonoFwInputs, FrameOfTheWrongSize) {
  const std::string sequence = MakeSequence(dir_ + "/small", 3, 3, 320, 180);
  ExpectError({VocabularyPath(), SettingsPath(), sequence, "--out", dir_ + "/out"}, kExitFailure,
              sequence + "/images/000000.png: " + SettingsPath() +
                  ": frame is 320x180 but Camera.width x Camera.height is 640x360");
}

// A frame of another size in the middle of the run ends it, but what was
// computed before it is written: every output file, stats.json saying why.
TEST_F(MonoFwInputs, FrameOfTheWrongSizeMidRunKeepsTheOutputsSoFar) {
  const std::string sequence = MakeSequence(dir_ + "/mixed", 5, 5);
  cv::imwrite(sequence + "/images/000003.png", cv::Mat(180, 320, CV_8UC1, cv::Scalar(40)));
  const std::string out = dir_ + "/out";
  const CommandResult result = RunCommand(MonoFwCommand({VocabularyPath(), SettingsPath(), sequence, "--out", out}), dir_);
  EXPECT_EQ(result.exit_code, kExitFailure) << result.err;
  EXPECT_EQ(result.err, "mono_fw: " + sequence + "/images/000003.png: " + SettingsPath() +
                            ": frame is 320x180 but Camera.width x Camera.height is 640x360; stopped after 3 "
                            "frames, their outputs are written\n");
  for (const char* file : {"CameraTrajectory.txt", "KeyFrameTrajectory.txt", "MapPoints.ply", "stats.json"})
    EXPECT_TRUE(fs::exists(out + "/" + file)) << file;
  const std::vector<std::string> v =
      JsonQuery(out + "/stats.json", {"summary.frames_processed", "summary.interrupted", "summary.stopped_by"}, dir_);
  EXPECT_EQ(v[0], "3");
  EXPECT_EQ(v[1], "true");
  EXPECT_EQ(v[2], "\"error\"");
}

TEST_F(MonoFwInputs, OutputFolderNotWritable) {
  const std::string file = dir_ + "/a_file";
  WriteText(file, "x");
  const std::string out = file + "/out";
  ExpectError({VocabularyPath(), SettingsPath(), sequence_, "--out", out}, kExitFailure,
              out + ": cannot create the output folder (Not a directory)");
  ExpectError({VocabularyPath(), SettingsPath(), sequence_, "--out", file}, kExitFailure,
              file + ": output path is not a folder");
}

TEST_F(MonoFwInputs, SaveFramesFolderCannotBeCreated) {
  const std::string out = dir_ + "/out";
  fs::create_directories(out);
  WriteText(out + "/frames", "a file where the frames folder would go");
  ExpectError({VocabularyPath(), SettingsPath(), sequence_, "--out", out, "--save-frames"}, kExitFailure,
              out + "/frames: cannot create the frames folder (Not a directory)");
}

// Issue #17: the map file, by --load-map / --save-map or the settings keys.
TEST_F(MonoFwInputs, MapFileErrorsComeBeforeAnyFrame) {
  const std::string out = dir_ + "/out";
  const std::string missing = dir_ + "/missing.atlas";
  ExpectError({VocabularyPath(), SettingsPath(), sequence_, "--out", out, "--load-map", missing}, kExitFailure,
              missing + ": no such file");
  const std::string garbage = dir_ + "/garbage.atlas";
  WriteText(garbage, "not a map at all, just some text");
  ExpectError({VocabularyPath(), SettingsPath(), sequence_, "--out", out, "--load-map", garbage}, kExitFailure,
              garbage + ": not an atlas file (wrong magic bytes)");
  const std::string unwritable = dir_ + "/no_such_folder/map.atlas";
  ExpectError({VocabularyPath(), SettingsPath(), sequence_, "--out", out, "--save-map", unwritable}, kExitFailure,
              unwritable + ": the map file cannot be written");
  // The ORB-SLAM3 keys do the same; the command line wins over them.
  const std::string settings = dir_ + "/with_atlas_keys.yaml";
  WriteText(settings, ReadText(SettingsPath()) + "\nSystem.LoadAtlasFromFile: \"" + missing + "\"\n");
  ExpectError({VocabularyPath(), settings, sequence_, "--out", out}, kExitFailure, missing + ": no such file");
  ExpectError({VocabularyPath(), settings, sequence_, "--out", out, "--load-map", garbage}, kExitFailure,
              garbage + ": not an atlas file (wrong magic bytes)");
  ExpectError({VocabularyPath(), SettingsPath(), sequence_, "--out", out, "--localization"}, kExitFailure,
              SettingsPath() + ": localization mode needs a map (--load-map or System.LoadAtlasFromFile)");
  EXPECT_FALSE(fs::exists(out + "/CameraTrajectory.txt"));
}

TEST_F(MonoFwInputs, BadCommandLinePrintsUsage) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{}, "expected VOCABULARY SETTINGS SEQUENCE, got 0 arguments"},
      {{VocabularyPath(), SettingsPath()}, "expected VOCABULARY SETTINGS SEQUENCE, got 2 arguments"},
      {{VocabularyPath(), SettingsPath(), sequence_, "extra"},
       "expected VOCABULARY SETTINGS SEQUENCE, got 4 arguments"},
      {{VocabularyPath(), SettingsPath(), sequence_, "--frames", "3"}, "unknown option --frames"},
      {{VocabularyPath(), SettingsPath(), sequence_, "--max-frames", "0"},
       "--max-frames: expected a positive integer, got '0'"},
      {{VocabularyPath(), SettingsPath(), sequence_, "--max-frames", "3x"},
       "--max-frames: expected a positive integer, got '3x'"},
      {{VocabularyPath(), SettingsPath(), sequence_, "--out"}, "--out needs a value"},
  };
  for (const auto& [args, message] : cases) {
    const CommandResult result = RunCommand(MonoFwCommand(args), dir_);
    EXPECT_EQ(result.exit_code, kExitUsage) << message;
    EXPECT_EQ(result.err.rfind("mono_fw: " + message + "\nusage: mono_fw VOCABULARY SETTINGS SEQUENCE", 0), 0u)
        << result.err;
    EXPECT_NE(result.err.find("130 stopped by SIGINT"), std::string::npos);
  }
  const CommandResult help = RunCommand(MonoFwCommand({"--help"}), dir_);
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_EQ(help.out.rfind("usage: mono_fw VOCABULARY SETTINGS SEQUENCE", 0), 0u);
  EXPECT_EQ(help.err, "");
}

// Issue #19: a bad --viewer value is one line (exit 2, no usage text); a port
// in use is one line and exit 1 before any frame (no output written).
TEST_F(MonoFwInputs, BadViewerAddressIsOneLine) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--viewer", "localhost:99999"},
       "--viewer 'localhost:99999': the port must be 0-65535 (expected PORT, HOST:PORT or [IPV6]:PORT)"},
      {{"--viewer", "web"}, "--viewer 'web': the port 'web' is not a number (expected PORT, HOST:PORT or [IPV6]:PORT)"},
      {{"--viewer", "a b:80"},
       "--viewer 'a b:80': the host 'a b' has a character other than letters, digits, '.' and '-' (expected PORT, "
       "HOST:PORT or [IPV6]:PORT)"},
      {{"--viewer-hold", "5"}, "--viewer-hold needs --viewer"},
      {{"--viewer", "8080", "--viewer-hold", "-1"}, "--viewer-hold: expected seconds >= 0, got '-1'"},
  };
  for (const auto& [options, message] : cases) {
    std::vector<std::string> args = {VocabularyPath(), SettingsPath(), sequence_, "--out", dir_ + "/out"};
    args.insert(args.end(), options.begin(), options.end());
    ExpectError(args, kExitUsage, message);
  }
}

TEST_F(MonoFwInputs, ViewerPortInUseFailsBeforeAnyFrame) {
  const int listener = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  ASSERT_EQ(listen(listener, 1), 0);
  socklen_t length = sizeof(address);
  getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length);
  const int port = ntohs(address.sin_port);
  const std::string out = dir_ + "/out";
  ExpectError({VocabularyPath(), SettingsPath(), sequence_, "--out", out, "--viewer", "127.0.0.1:" + std::to_string(port)},
              kExitFailure, "--viewer: cannot listen on 127.0.0.1:" + std::to_string(port) + " (the port is in use)");
  EXPECT_FALSE(fs::exists(out + "/stats.json")) << "nothing processed";
  close(listener);
}

/// Noise images, so that ORB finds features; fixed seed.
std::vector<cv::Mat> NoiseImages(int count) {
  cv::RNG rng(5);
  std::vector<cv::Mat> images;
  for (int i = 0; i < count; ++i) {
    cv::Mat image(360, 640, CV_8UC3);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    images.push_back(image);
  }
  return images;
}

TEST_F(MonoFwInputs, VideoFileRuns) {
  constexpr int kFrames = 12;
  constexpr double kVideoFps = 25.0;
  const std::string video = dir_ + "/flight.avi";
  {
    cv::VideoWriter writer(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kVideoFps, cv::Size(640, 360));
    ASSERT_TRUE(writer.isOpened());
    for (const cv::Mat& image : NoiseImages(kFrames)) writer.write(image);
  }
  const std::string out = dir_ + "/out";
  const CommandResult result =
      RunCommand(MonoFwCommand({VocabularyPath(), SettingsPath(), video, "--out", out, "--max-frames", "10"}), dir_);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  const std::vector<std::string> v = JsonQuery(
      out + "/stats.json",
      {"sequence", "summary.frames", "summary.sequence_frames", "frames.#", "frames.9.timestamp", "options.max_frames"},
      dir_);
  EXPECT_EQ(v[0], "\"" + video + ": video, 12 frames, timestamps from the video container\"");
  EXPECT_EQ(v[1], "10");
  EXPECT_EQ(v[2], std::to_string(kFrames));
  EXPECT_EQ(v[3], "10");
  EXPECT_NEAR(std::stod(v[4]), 9 / kVideoFps, 1e-6);
  EXPECT_EQ(v[5], "10");
  EXPECT_NE(result.out.find("frames      10 read, 0 skipped"), std::string::npos) << result.out;
}

TEST_F(MonoFwInputs, ImageFolderRuns) {
  const std::string folder = dir_ + "/pictures";
  fs::create_directories(folder);
  const std::vector<cv::Mat> images = NoiseImages(6);
  for (size_t i = 0; i < images.size(); ++i) {
    cv::imwrite(folder + "/shot_" + std::to_string(i) + ".jpg", images[i]);
  }
  const std::string out = dir_ + "/out";
  const CommandResult result =
      RunCommand(MonoFwCommand({VocabularyPath(), SettingsPath(), folder, "--out", out, "--no-stabilizer"}), dir_);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<std::string> v = JsonQuery(
      out + "/stats.json", {"sequence", "frames.#", "frames.5.timestamp", "options.stabilizer", "options.enhancer"},
      dir_);
  EXPECT_EQ(v[0], "\"" + folder + ": image folder, 6 frames, timestamps from the fallback frame rate (30 fps)\"");
  EXPECT_EQ(v[1], "6");
  EXPECT_NEAR(std::stod(v[2]), 5 / 30.0, 1e-9);  // Camera.fps 30.
  EXPECT_EQ(v[3], "false");
  EXPECT_EQ(v[4], "true");
}

// report.html: written next to the other outputs; without matplotlib (report.py
// exits 3) one warning line and the run's status; a failing script is one
// error line and exit 1, every other output still written.
TEST_F(MonoFwInputs, ReportIsWrittenOrItsAbsenceIsOneLine) {
  const std::string folder = dir_ + "/pictures";
  fs::create_directories(folder);
  const std::vector<cv::Mat> images = NoiseImages(6);
  for (size_t i = 0; i < images.size(); ++i) cv::imwrite(folder + "/shot_" + std::to_string(i) + ".jpg", images[i]);
  const std::vector<std::string> args = {VocabularyPath(), SettingsPath(), folder, "--no-stabilizer"};
  auto run = [&](const std::string& out, const std::string& script) {
    std::vector<std::string> full = args;
    full.insert(full.end(), {"--out", out});
    const std::string env = script.empty() ? "" : "FWSLAM_REPORT_SCRIPT=" + ShellQuote(script) + " ";
    return RunCommand(env + MonoFwCommand(full), dir_);
  };
  const CommandResult real = run(dir_ + "/real", "");
  ASSERT_EQ(real.exit_code, 0) << real.err;
  EXPECT_EQ(real.err, "");
  EXPECT_TRUE(fs::is_regular_file(dir_ + "/real/report.html"));
  EXPECT_NE(real.out.find(dir_ + "/real/report.html"), std::string::npos) << real.out;

  const std::string missing = dir_ + "/no_matplotlib.py";
  WriteText(missing, "import sys\nprint('report.py: matplotlib is missing', file=sys.stderr)\nsys.exit(3)\n");
  const CommandResult unavailable = run(dir_ + "/unavailable", missing);
  EXPECT_EQ(unavailable.exit_code, 0);
  EXPECT_EQ(unavailable.err, "mono_fw: warning: report.html not written: report.py: matplotlib is missing\n");
  EXPECT_FALSE(fs::exists(dir_ + "/unavailable/report.html"));

  const std::string failing = dir_ + "/failing.py";
  WriteText(failing, "import sys\nprint('Traceback ...', file=sys.stderr)\nprint('ValueError: bad', file=sys.stderr)\n"
                     "sys.exit(1)\n");
  const CommandResult failed = run(dir_ + "/failed", failing);
  EXPECT_EQ(failed.exit_code, kExitFailure);
  EXPECT_EQ(failed.err, "mono_fw: " + dir_ + "/failed/report.html: ValueError: bad\n");
  EXPECT_TRUE(fs::is_regular_file(dir_ + "/failed/stats.json"));
  EXPECT_TRUE(fs::is_regular_file(dir_ + "/failed/CameraTrajectory.txt"));
}

}  // namespace
}  // namespace fwslam::test
