// mono_fw end to end on the rendered jittered straight flight (fixture
// seq_straight_flap8: 10 s, 640x360, ~8 Hz flapping, vibration, blur), in
// deterministic mode (a copy of its camera.yaml with System.deterministic 1):
//  - a full run: exit 0, every output present and parseable and consistent
//    with stats.json, >= 95 % of the frames tracked, ATE (Sim(3), through
//    scripts/evaluate_ate.py) <= 1 % of the path against ground truth and
//    within the GPS noise (its sigmas from meta.json) against gps.csv;
//  - SIGINT half-way: exit 130, every output written, a valid TUM trajectory
//    with fewer poses; SIGTERM early: exit 143, outputs written;
//  - a corrupt image in the middle: one warning naming it, skipped, counted,
//    the run succeeds; --save-frames writes the other frames as preprocessed;
//  - --realtime: the frames are handed at the camera's pace (the run lasts at
//    least the video's duration) and the lateness is reported.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../testing/sequence_edit.h"
#include "app_test_helpers.h"
#include "fwslam/core/timer.h"
#include "fwslam/io/trajectory_io.h"

namespace fwslam::test {
namespace {

namespace fs = std::filesystem;

constexpr int kSequenceFrames = 300;       // 10 s at 30 fps.
constexpr double kMinTrackedFraction = 0.95;
// ATE vs ground truth, fraction of the path length: runs reach 0.035-0.05 m
// of 91.8 m (0.04-0.06 %); 0.2 % catches a regression with a margin (issue #18).
constexpr double kMaxAtePathFraction = 0.002;
constexpr double kFlappingHz = 8.0;           // fw_synth --flap-hz 7.8:8.2.
constexpr double kFlappingToleranceHz = 0.5;
constexpr int kCorruptFrames = 90;            // Frames of the corrupt-image sequence ...
constexpr int kCorruptIndex = 45;             // ... and the one made unreadable.

std::string FixtureDir() { return std::string(FWSLAM_TEST_DATA_DIR) + "/straight_flap8"; }

std::string EvaluateAte(const std::string& trajectory, const std::vector<std::string>& reference,
                        const std::string& json, const std::string& scratch) {
  std::string command = "/usr/bin/python3 " + ShellQuote(std::string(FWSLAM_SOURCE_DIR) + "/scripts/evaluate_ate.py") +
                        " --est " + ShellQuote(trajectory) + " --json " + ShellQuote(json);
  for (const std::string& arg : reference) command += " " + ShellQuote(arg);
  const CommandResult result = RunCommand(command, scratch);
  if (result.exit_code != 0) throw Error("evaluate_ate.py failed: " + result.err);
  return result.out;
}

/// Every output of a run is there and parses; returns the trajectory.
std::vector<StampedPose> CheckOutputs(const std::string& out, const std::string& scratch) {
  for (const char* name : {"CameraTrajectory.txt", "KeyFrameTrajectory.txt", "MapPoints.ply", "stats.json"}) {
    EXPECT_TRUE(fs::is_regular_file(out + "/" + name)) << name;
  }
  const std::string stats = out + "/stats.json";
  const std::vector<std::string> summary = JsonQuery(
      stats, {"summary.trajectory_poses", "summary.keyframes", "summary.map_points", "frames.#",
              "summary.frames_processed"},
      scratch);
  const std::vector<StampedPose> trajectory = ReadTumTrajectory(out + "/CameraTrajectory.txt");
  EXPECT_EQ(std::to_string(trajectory.size()), summary[0]);
  for (size_t i = 1; i < trajectory.size(); ++i) {
    EXPECT_GT(trajectory[i].timestamp, trajectory[i - 1].timestamp) << "pose " << i;
  }
  EXPECT_EQ(std::to_string(ReadTumTrajectory(out + "/KeyFrameTrajectory.txt").size()), summary[1]);
  const std::vector<Vec3> points = ReadPlyPoints(out + "/MapPoints.ply");
  EXPECT_EQ(std::to_string(points.size()), summary[2]);
  for (const Vec3& p : points) EXPECT_TRUE(p.allFinite());
  EXPECT_EQ(summary[3], summary[4]);
  return trajectory;
}

class MonoFwRun : public ::testing::Test {
 protected:
  struct FullRun {
    CommandResult result;
    double seconds = 0;  ///< Wall time of the whole process.
    std::string out;
    std::string scratch;
  };

  static void SetUpTestSuite() {
    const std::string dir = FreshDir("run");
    settings_ = dir + "/camera_deterministic.yaml";
    WriteText(settings_, ReadText(FixtureDir() + "/camera.yaml") + "\nSystem.deterministic: 1\n");
    full_ = std::make_unique<FullRun>();
    full_->out = dir + "/full";
    full_->scratch = dir;
    const Timer timer;
    full_->result = RunCommand(
        MonoFwCommand({VocabularyPath(), settings_, FixtureDir(), "--out", full_->out, "--quiet"}), dir);
    full_->seconds = timer.ElapsedMs() / 1000.0;
  }
  static void TearDownTestSuite() { full_.reset(); }
  /// Early in a run: a tenth of the full run (which scales with the machine's
  /// load, as start-up does), at least a second.
  static double EarlyDelaySeconds() { return std::max(1.0, 0.1 * full_->seconds); }

  static std::string settings_;
  static std::unique_ptr<FullRun> full_;
};

std::string MonoFwRun::settings_;
std::unique_ptr<MonoFwRun::FullRun> MonoFwRun::full_;

TEST_F(MonoFwRun, FullRunTracksAccuratelyAndWritesEveryOutput) {
  const FullRun& run = *full_;
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  EXPECT_EQ(run.result.err.find('\r'), std::string::npos) << "progress line without a terminal";
  EXPECT_EQ(run.result.err, "");
  EXPECT_NE(run.result.out.find("frames      300 read, 0 skipped, "), std::string::npos) << run.result.out;
  EXPECT_NE(run.result.out.find("outputs     " + run.out + "/CameraTrajectory.txt"), std::string::npos);

  const std::vector<StampedPose> trajectory = CheckOutputs(run.out, run.scratch);
  const std::string stats = run.out + "/stats.json";
  const std::vector<std::string> v = JsonQuery(
      stats,
      {"summary.frames", "summary.skipped_frames", "summary.tracked_fraction", "summary.interrupted",
       "summary.initialization_frame", "summary.fps", "summary.median_ms.total", "frames.0.index",
       "frames.299.index", "frames.200.state", "frames.200.flapping_hz", "frames.200.times_ms.extract",
       "frames.200.features", "frames.200.map_matches", "settings", "vocabulary", "skipped.#",
       "options.stabilizer", "options.enhancer", "summary.stopped_by", "frames.200.rotation_prior"},
      run.scratch);
  EXPECT_EQ(v[0], std::to_string(kSequenceFrames));
  EXPECT_EQ(v[1], "0");
  const double tracked = std::stod(v[2]);
  EXPECT_DOUBLE_EQ(tracked, static_cast<double>(trajectory.size()) / kSequenceFrames);
  EXPECT_GE(tracked, kMinTrackedFraction);
  EXPECT_EQ(v[3], "false");
  EXPECT_LT(std::stol(v[4]), kSequenceFrames / 10) << "initialization frame";
  EXPECT_GT(std::stod(v[5]), 0.0);
  EXPECT_GT(std::stod(v[6]), 0.0);
  EXPECT_EQ(v[7], "0");
  EXPECT_EQ(v[8], "299");
  EXPECT_EQ(v[9], "\"OK\"");
  EXPECT_NEAR(std::stod(v[10]), kFlappingHz, kFlappingToleranceHz);
  EXPECT_GT(std::stod(v[11]), 0.0);
  EXPECT_GT(std::stol(v[12]), std::stol(v[13]));
  EXPECT_GT(std::stol(v[13]), 30);
  EXPECT_EQ(v[14], "\"" + settings_ + "\"");
  EXPECT_EQ(v[15], "\"" + VocabularyPath() + "\"");
  EXPECT_EQ(v[16], "0");
  EXPECT_EQ(v[17], "true");
  EXPECT_EQ(v[18], "true");
  EXPECT_EQ(v[19], "null");
  EXPECT_EQ(v[20], "true") << "the stabilizer's rotation prior on a tracked jittered frame";
  // The scale self-check (issue #18) ran on this healthy flight and found nothing (stderr is empty too).
  const std::vector<std::string> scale =
      JsonQuery(stats, {"summary.scale_collapses", "summary.scale_collapse_events.#", "frames.0.scale_check"},
                run.scratch);
  EXPECT_EQ(scale[0], "0");
  EXPECT_EQ(scale[1], "0");
  EXPECT_EQ(scale[2], "null") << "the first frame made no keyframe with two windows of history";
  // Every mapped keyframe goes through "process" and "total", local BA at most as often, and every
  // keyframe in the map was mapped (culled ones count too); the run log says the same.
  const std::vector<std::string> mapped =
      JsonQuery(stats,
                {"summary.mapping_keyframes.process", "summary.mapping_keyframes.total",
                 "summary.mapping_keyframes.local_ba", "summary.keyframes"},
                run.scratch);
  EXPECT_EQ(mapped[0], mapped[1]);
  EXPECT_LE(std::stod(mapped[2]), std::stod(mapped[1]));
  EXPECT_GE(std::stod(mapped[1]), std::stod(mapped[3])) << "every keyframe in the map was mapped";
  EXPECT_NE(run.result.out.find("keyframes   through each local-mapping stage: process "), std::string::npos)
      << run.result.out;

  const double path_length = JsonNumber(FixtureDir() + "/meta.json", "path_length_m", run.scratch);
  const std::string ate_gt = run.scratch + "/ate_gt.json";
  EvaluateAte(run.out + "/CameraTrajectory.txt", {"--gt", FixtureDir() + "/groundtruth.txt"}, ate_gt,
              run.scratch);
  const double rmse_gt = JsonNumber(ate_gt, "ate_m.rmse", run.scratch);
  const std::string ate_gps = run.scratch + "/ate_gps.json";
  EvaluateAte(run.out + "/CameraTrajectory.txt",
              {"--gps", FixtureDir() + "/gps.csv", "--geodetic-tool", std::string(FWSLAM_BIN_DIR) + "/fw_geodetic"},
              ate_gps, run.scratch);
  const double rmse_gps = JsonNumber(ate_gps, "ate_m.rmse", run.scratch);
  std::printf("mono_fw straight_flap8: %.1f s, tracked %.1f %%, ATE %.4f m vs truth (%.3f %% of %.1f m), "
              "%.3f m vs GPS\n",
              run.seconds, 100 * tracked, rmse_gt, 100 * rmse_gt / path_length, path_length, rmse_gps);
  EXPECT_LE(rmse_gt, kMaxAtePathFraction * path_length);
  // GPS is the truth plus a random walk and white noise (meta.json "gps"):
  // the aligned estimate must be within that noise of it.
  const std::vector<std::string> gps = JsonQuery(
      FixtureDir() + "/meta.json", {"gps.walk_sigma_m", "gps.walk_vertical_sigma_m", "gps.white_sigma_m"},
      run.scratch);
  const double walk = std::stod(gps[0]), walk_vertical = std::stod(gps[1]), white = std::stod(gps[2]);
  EXPECT_LE(rmse_gps, std::sqrt(2 * walk * walk + walk_vertical * walk_vertical + 3 * white * white));
  EXPECT_GT(JsonNumber(ate_gt, "coverage", run.scratch), kMinTrackedFraction);
}

TEST_F(MonoFwRun, SigintMidRunWritesEverythingComputedSoFar) {
  ASSERT_EQ(full_->result.exit_code, 0);
  const size_t full_poses = ReadTumTrajectory(full_->out + "/CameraTrajectory.txt").size();
  const std::string dir = FreshDir("sigint");
  const std::string out = dir + "/out";
  // Half of the full run's time: well after initialization, well before the end.
  const double delay_s = 0.5 * full_->seconds;
  const CommandResult result = RunCommand(
      "timeout --preserve-status -s INT " + std::to_string(delay_s) + " " +
          MonoFwCommand({VocabularyPath(), settings_, FixtureDir(), "--out", out, "--quiet"}),
      dir);
  EXPECT_EQ(result.exit_code, 130) << result.err;
  EXPECT_EQ(result.err.rfind("mono_fw: SIGINT: stopping after ", 0), 0u) << result.err;
  EXPECT_EQ(CountLines(result.err), 1) << result.err;
  EXPECT_NE(result.out.find("interrupted by SIGINT"), std::string::npos) << result.out;

  const std::vector<StampedPose> trajectory = CheckOutputs(out, dir);
  EXPECT_GT(trajectory.size(), 0u);
  EXPECT_LT(trajectory.size(), full_poses);
  const std::vector<std::string> v =
      JsonQuery(out + "/stats.json", {"summary.interrupted", "summary.stopped_by", "summary.frames"}, dir);
  EXPECT_EQ(v[0], "true");
  EXPECT_EQ(v[1], "\"SIGINT\"");
  EXPECT_LT(std::stol(v[2]), kSequenceFrames);
}

TEST_F(MonoFwRun, RealtimeHandsTheFramesAtTheCamerasPaceAndReportsLateness) {
  ASSERT_EQ(full_->result.exit_code, 0);
  const std::vector<std::string> offline =
      JsonQuery(full_->out + "/stats.json", {"summary.realtime", "options.live_camera"}, full_->scratch);
  EXPECT_EQ(offline[0], "false");
  EXPECT_EQ(offline[1], "false");
  constexpr int kFrames = 60;  // 2 s of video at 30 fps.
  const std::string dir = FreshDir("realtime");
  const std::string out = dir + "/out";
  const CommandResult result = RunCommand(
      MonoFwCommand({VocabularyPath(), settings_, FixtureDir(), "--out", out, "--max-frames", std::to_string(kFrames),
                     "--realtime", "--quiet"}),
      dir);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("realtime    frames taken late by median "), std::string::npos) << result.out;
  const std::vector<std::string> v =
      JsonQuery(out + "/stats.json",
                {"summary.realtime", "summary.wall_s", "summary.late_median_ms", "summary.late_max_ms",
                 "summary.camera_buffer_frames", "frames.0.timestamp", "frames.59.timestamp",
                 "options.live_camera"},
                dir);
  EXPECT_EQ(v[0], "true");
  EXPECT_EQ(v[7], "true");  // Replayed as a live camera.
  // The last frame is handed no earlier than its time after the first.
  const double video_s = std::stod(v[6]) - std::stod(v[5]);
  EXPECT_NEAR(video_s, (kFrames - 1) / 30.0, 1e-6);
  EXPECT_GE(std::stod(v[1]), video_s);
  EXPECT_GE(std::stod(v[2]), 0.0);
  EXPECT_GE(std::stod(v[3]), std::stod(v[2]));
  EXPECT_EQ(std::stoi(v[4]), static_cast<int>(std::ceil(std::stod(v[3]) * 30.0 / 1000.0)));
}

TEST_F(MonoFwRun, SigtermEarlyStillWritesTheOutputs) {
  ASSERT_EQ(full_->result.exit_code, 0);
  const std::string dir = FreshDir("sigterm");
  const std::string out = dir + "/out";
  const CommandResult result = RunCommand(
      "timeout --preserve-status -s TERM " + std::to_string(EarlyDelaySeconds()) + " " +
          MonoFwCommand({VocabularyPath(), settings_, FixtureDir(), "--out", out, "--quiet"}),
      dir);
  EXPECT_EQ(result.exit_code, 143) << result.err;
  CheckOutputs(out, dir);
  EXPECT_EQ(JsonQuery(out + "/stats.json", {"summary.stopped_by"}, dir)[0], "\"SIGTERM\"");
}

// Issue #17: a run saves its map (--save-map); a second run over the same
// ground loads it (--load-map) and tracks in it from its first frame,
// without initializing a map of its own.
TEST_F(MonoFwRun, SavedMapIsLoadedAndTheNextRunTracksInIt) {
  const std::string dir = FreshDir("map_file");
  const std::string map_file = dir + "/flight.atlas";
  const CommandResult save = RunCommand(MonoFwCommand({VocabularyPath(), settings_, FixtureDir(), "--out",
                                                       dir + "/first", "--quiet", "--max-frames", "120",
                                                       "--save-map", map_file}),
                                        dir);
  ASSERT_EQ(save.exit_code, 0) << save.err;
  ASSERT_TRUE(fs::exists(map_file));
  EXPECT_NE(save.out.find(map_file), std::string::npos) << save.out;
  const CommandResult load = RunCommand(MonoFwCommand({VocabularyPath(), settings_, FixtureDir(), "--out",
                                                       dir + "/second", "--quiet", "--max-frames", "90",
                                                       "--load-map", map_file}),
                                        dir);
  ASSERT_EQ(load.exit_code, 0) << load.err;
  EXPECT_EQ(load.err.rfind("mono_fw: loaded 1 map(s), ", 0), 0u) << load.err;
  const std::vector<std::string> v =
      JsonQuery(dir + "/second/stats.json",
                {"summary.initializations", "summary.trajectory_poses", "summary.maps", "frames.0.map"}, dir);
  EXPECT_EQ(v[0], "0");                // Relocalized into the loaded map: no initialization.
  EXPECT_GE(std::stoi(v[1]), 85);      // Of the 90 frames.
  EXPECT_EQ(v[2], "1");                // The empty start map was dropped.
  EXPECT_NE(v[3], "null");             // Tracked from the first frame on.
}

TEST_F(MonoFwRun, CorruptImageIsReportedAndSkipped) {
  // The first frames of the fixture as links, one replaced by garbage.
  const std::string dir = FreshDir("corrupt");
  const std::string sequence = dir + "/seq";
  fs::create_directories(sequence + "/images");
  const std::string times = ReadText(FixtureDir() + "/times.txt");
  std::istringstream lines(times);
  std::string kept;
  std::vector<double> stamps;
  for (std::string line; static_cast<int>(stamps.size()) < kCorruptFrames && std::getline(lines, line);) {
    if (line.empty() || line[0] == '#') continue;
    kept += line + "\n";
    stamps.push_back(std::stod(line));
  }
  ASSERT_EQ(static_cast<int>(stamps.size()), kCorruptFrames);
  WriteText(sequence + "/times.txt", kept);
  std::string corrupt_file;
  for (int i = 0; i < kCorruptFrames; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    const std::string target = sequence + "/images/" + name;
    if (i == kCorruptIndex) {
      // Zeroed, as after an interrupted copy. (A damaged PNG also makes
      // libpng print a line of its own on stderr, which mono_fw cannot stop.)
      WriteText(target, std::string(4096, '\0'));
      corrupt_file = target;
    } else {
      fs::create_symlink(FixtureDir() + "/images/" + name, target);
    }
  }
  const std::string out = dir + "/out";
  const CommandResult result =
      RunCommand(MonoFwCommand({VocabularyPath(), settings_, sequence, "--out", out, "--quiet", "--save-frames"}), dir);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "mono_fw: warning: " + corrupt_file +
                            ": cannot decode image (corrupt or unsupported format); frame 45 skipped\n");

  const std::vector<StampedPose> trajectory = CheckOutputs(out, dir);
  const std::vector<std::string> v = JsonQuery(
      out + "/stats.json",
      {"summary.frames", "summary.skipped_frames", "skipped.0.index", "skipped.0.reason", "frames.#",
       "frames.44.index", "frames.45.index", "summary.tracked_fraction"},
      dir);
  EXPECT_EQ(v[0], std::to_string(kCorruptFrames));
  EXPECT_EQ(v[1], "1");
  EXPECT_EQ(v[2], std::to_string(kCorruptIndex));
  EXPECT_EQ(v[3], "\"" + corrupt_file + ": cannot decode image (corrupt or unsupported format)\"");
  EXPECT_EQ(v[4], std::to_string(kCorruptFrames - 1));
  EXPECT_EQ(v[5], "44");
  EXPECT_EQ(v[6], "46");
  EXPECT_GE(std::stod(v[7]), kMinTrackedFraction);
  for (const StampedPose& pose : trajectory) {
    EXPECT_NE(pose.timestamp, stamps[kCorruptIndex]) << "the skipped frame has a pose";
  }

  // --save-frames: one stabilized + enhanced colour frame per decoded frame,
  // named by the sequence's frame number (the skipped one has none).
  int saved = 0;
  for (const auto& entry : fs::directory_iterator(out + "/frames")) saved += entry.path().extension() == ".png";
  EXPECT_EQ(saved, kCorruptFrames - 1);
  EXPECT_FALSE(fs::exists(out + "/frames/000045.png"));
  const cv::Mat raw = cv::imread(FixtureDir() + "/images/000046.png", cv::IMREAD_UNCHANGED);
  const cv::Mat processed = cv::imread(out + "/frames/000046.png", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(processed.empty());
  EXPECT_EQ(processed.size(), raw.size());
  EXPECT_EQ(processed.channels(), raw.channels());
  EXPECT_GT(cv::norm(processed, raw, cv::NORM_L1) / static_cast<double>(raw.total() * raw.channels()), 1.0)
      << "the saved frame is the preprocessed one, not the input";
}

// Issue #20: frames as cameras deliver them. The first 90 frames of the
// fixture with frames 30-32 dropped (a gap of four periods) and 60 dropped (a
// gap of two), line 46 repeating the previous timestamp and line 71 going back
// in time: one warning per mis-stamped line naming it, those frames skipped,
// the gaps in stats.json, the run still tracked.
TEST_F(MonoFwRun, GapsAndMisStampedFramesAreReported) {
  const std::string dir = FreshDir("timestamps");
  const std::string sequence = dir + "/seq";
  constexpr double kPeriod = 1.0 / 30.0;
  std::vector<EditedFrame> frames = KeptFrames(FixtureDir(), [](size_t i) {
    return i < 90 && (i < 30 || i > 32) && i != 60;
  });
  frames[42].timestamp = frames[41].timestamp;         // Line 43: frame 45 stamped as frame 44.
  frames[66].timestamp = frames[65].timestamp - 0.5;  // Line 67: frame 70 half a second back.
  WriteEditedSequence(FixtureDir(), sequence, frames);
  const std::string out = dir + "/out";
  const CommandResult result = RunCommand(MonoFwCommand({VocabularyPath(), settings_, sequence, "--out", out, "--quiet"}), dir);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string times = sequence + "/times.txt";
  std::istringstream err(result.err);
  std::vector<std::string> lines;
  for (std::string line; std::getline(err, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 2u) << result.err;
  EXPECT_EQ(lines[0].rfind("mono_fw: warning: " + times + " line 43: timestamp ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(" repeats the previous frame's ("), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find(", line 42); frame 000042.png skipped"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[1].rfind("mono_fw: warning: " + times + " line 67: timestamp ", 0), 0u) << lines[1];
  EXPECT_NE(lines[1].find(" goes back before the previous frame's ("), std::string::npos) << lines[1];

  CheckOutputs(out, dir);
  const std::vector<std::string> v = JsonQuery(
      out + "/stats.json",
      {"summary.frames", "summary.timestamps.gaps", "summary.timestamps.largest_gap_s",
       "summary.timestamps.median_step_s", "summary.timestamps.frames_out_of_order", "summary.tracked_fraction"},
      dir);
  EXPECT_EQ(v[0], std::to_string(frames.size() - 2));
  // The repeated line's frame is skipped too: line 42 -> 44 is a step of two periods.
  EXPECT_EQ(v[1], "4");
  EXPECT_NEAR(std::stod(v[2]), 4 * kPeriod, 1e-6);
  EXPECT_NEAR(std::stod(v[3]), kPeriod, 1e-6);
  EXPECT_EQ(v[4], "2");
  EXPECT_GE(std::stod(v[5]), kMinTrackedFraction);
  EXPECT_NE(result.out.find("timestamps  4 gaps (largest 0.133 s, median step 0.033 s), 2 frames out of order skipped"),
            std::string::npos)
      << result.out;
}

}  // namespace
}  // namespace fwslam::test
