// mono_fw: FW-ORB-SLAM on a monocular sequence, ORB-SLAM3's mono examples'
// argument order (vocabulary, settings, sequence). See kUsage below.
//
// Runs System over every frame, then writes the trajectories, the map points
// and stats.json into the output folder. Ctrl-C (SIGINT) or SIGTERM stops the
// loop after the current frame; the frames the stabilizer still holds are
// tracked and everything is written, then the exit status tells the signal.

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <system_error>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fwslam/core/error.h"
#include "fwslam/core/heap.h"
#include "fwslam/core/realtime_pacer.h"
#include "fwslam/core/timer.h"
#include "fwslam/io/atomic_file.h"
#include "fwslam/io/image_sequence.h"
#include "fwslam/io/ply_writer.h"
#include "fwslam/io/trajectory_io.h"
#include "fwslam/app/run_stats.h"
#include "fwslam/io/sequence_prefetcher.h"
#include "fwslam/config/settings.h"
#include "fwslam/config/system_settings.h"
#include "fwslam/slam/system.h"

namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: mono_fw VOCABULARY SETTINGS SEQUENCE [--out DIR] [--no-stabilizer] [--no-enhancer]\n"
    "               [--max-frames N] [--realtime] [--save-frames] [--load-map FILE]\n"
    "               [--save-map FILE] [--localization] [--quiet]\n"
    "\n"
    "  VOCABULARY  bag-of-words vocabulary (Vocabulary/fw_orb_vocab.bin)\n"
    "  SETTINGS    ORB-SLAM3 monocular settings file (+ Stabilizer.*, Enhancer.*, System.*;\n"
    "              config/reference.yaml documents every key)\n"
    "  SEQUENCE    a sequence folder (images/ + times.txt or rgb.txt), a folder of images\n"
    "              (timestamps from Camera.fps) or a video file OpenCV can open\n"
    "\n"
    "  --out DIR        output folder, created if missing (default: the current folder)\n"
    "  --no-stabilizer  turn the FFT video stabilizer off (the settings' Stabilizer.enable)\n"
    "  --no-enhancer    turn the contrast enhancer off (the settings' Enhancer.enable)\n"
    "  --max-frames N   process only the first N frames\n"
    "  --realtime       hand the frames at the camera's pace (their timestamps), as a live\n"
    "                   camera would, and report how late they were taken (sets\n"
    "                   System.liveCamera: fewer keyframes while the frames fall behind)\n"
    "  --save-frames    write the stabilized+enhanced frames into DIR/frames/NNNNNN.png\n"
    "                   (colour when the input is; NNNNNN is the sequence's frame number)\n"
    "  --load-map FILE  load the maps of an atlas file before the first frame; the first\n"
    "                   frames relocalize into any of them (System.LoadAtlasFromFile)\n"
    "  --save-map FILE  save every map to an atlas file after the run, also when stopped\n"
    "                   by Ctrl-C or SIGTERM (System.SaveAtlasToFile)\n"
    "  --localization   track against the loaded maps only, adding nothing to them; where\n"
    "                   they are out of view, visual odometry (System.localizationOnly)\n"
    "  --quiet          no progress line (it is shown only when stderr is a terminal)\n"
    "\n"
    "Writes DIR/CameraTrajectory.txt (TUM, real camera pose of every frame tracked in the map\n"
    "with the most frames), DIR/KeyFrameTrajectory.txt (TUM), DIR/MapPoints.ply (ASCII, world\n"
    "frame), DIR/stats.json (per frame and summary) and, for every other map of the run,\n"
    "DIR/CameraTrajectory_map<ID>.txt and DIR/KeyFrameTrajectory_map<ID>.txt. A frame that\n"
    "cannot be decoded is reported and skipped. Ctrl-C or SIGTERM stops after the current\n"
    "frame and still writes every output (a second Ctrl-C, a second or more later, aborts at\n"
    "once, without them).\n"
    "\n"
    "Exit status: 0 done, 1 bad input or failure (one line on stderr naming the file),\n"
    "2 bad command line, 130 stopped by SIGINT (Ctrl-C), 143 stopped by SIGTERM.\n";

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitSignalBase = 128;  ///< Shell convention: 128 + signal number.
constexpr double kProgressInterval_s = 0.1;  ///< Progress line refresh period, s.
constexpr size_t kPrefetchFrames = 2;        ///< Decoded frames waiting ahead of the tracker.
constexpr double kMsPerSecond = 1000.0;

// The only global state: written by the signal handler only, read by
// the frame loop (sig_atomic_t is what a handler may write).
volatile std::sig_atomic_t stop_signal = 0;
volatile std::sig_atomic_t first_signal_s = 0;  ///< CLOCK_MONOTONIC seconds of the first signal.

/// A repeat within this time is the same request (GNU timeout, for one,
/// signals the child and then its whole process group), not a second Ctrl-C.
constexpr int kSecondSignalAfter_s = 1;

/// The first SIGINT/SIGTERM sets stop_signal; one that comes more than
/// kSecondSignalAfter_s later ends the program at once (default action).
/// Only async-signal-safe calls here.
extern "C" void OnStopSignal(int signal) {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  if (stop_signal == 0) {
    stop_signal = signal;
    first_signal_s = static_cast<std::sig_atomic_t>(now.tv_sec);
  } else if (now.tv_sec - first_signal_s > kSecondSignalAfter_s) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);  // One handler at a time.
  sigaddset(&action.sa_mask, SIGTERM);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

const char* SignalName(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal";
}

class UsageError : public fwslam::Error {
 public:
  using fwslam::Error::Error;
};

struct Arguments {
  std::string vocabulary;
  std::string settings;
  std::string sequence;
  std::string out = ".";
  bool stabilizer = true;
  bool enhancer = true;
  long max_frames = -1;
  bool save_frames = false;
  bool realtime = false;
  bool quiet = false;
  bool help = false;
  bool localization = false;
  std::optional<std::string> load_map;  ///< Set: wins over System.LoadAtlasFromFile.
  std::optional<std::string> save_map;  ///< Set: wins over System.SaveAtlasToFile.
};

long ParseFrameCount(const std::string& text) {
  size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || value < 1) {
    throw UsageError("--max-frames: expected a positive integer, got '" + text + "'");
  }
  return value;
}

Arguments Parse(int argc, char** argv) {
  Arguments args;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      args.help = true;
    } else if (arg == "--out") {
      args.out = value();
    } else if (arg == "--no-stabilizer") {
      args.stabilizer = false;
    } else if (arg == "--no-enhancer") {
      args.enhancer = false;
    } else if (arg == "--max-frames") {
      args.max_frames = ParseFrameCount(value());
    } else if (arg == "--realtime") {
      args.realtime = true;
    } else if (arg == "--save-frames") {
      args.save_frames = true;
    } else if (arg == "--localization") {
      args.localization = true;
    } else if (arg == "--load-map") {
      args.load_map = value();
      if (args.load_map->empty()) throw UsageError("--load-map: empty file name");
    } else if (arg == "--save-map") {
      args.save_map = value();
      if (args.save_map->empty()) throw UsageError("--save-map: empty file name");
    } else if (arg == "--quiet") {
      args.quiet = true;
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw UsageError("unknown option " + arg);
    } else {
      positional.push_back(arg);
    }
  }
  if (args.help) return args;
  if (positional.size() != 3) {
    throw UsageError("expected VOCABULARY SETTINGS SEQUENCE, got " + std::to_string(positional.size()) +
                     " argument" + (positional.size() == 1 ? "" : "s"));
  }
  args.vocabulary = positional[0];
  args.settings = positional[1];
  args.sequence = positional[2];
  if (args.out.empty()) throw UsageError("--out: empty folder name");
  return args;
}

/// Creates the output folder and proves it writable before any work is done.
void PrepareOutputFolder(const std::string& dir) {
  std::error_code error;
  if (fs::exists(dir, error) && !fs::is_directory(dir, error)) {
    fwslam::ThrowInputError(dir, "output path is not a folder");
  }
  fs::create_directories(dir, error);
  if (error) fwslam::ThrowInputError(dir, "cannot create the output folder (" + error.message() + ")");
  const fs::path probe = fs::path(dir) / ".mono_fw_write_test";
  {
    std::ofstream out(probe);
    if (!out || !(out << "x") || !out.flush()) {
      fwslam::ThrowInputError(dir, "output folder is not writable");
    }
  }
  fs::remove(probe, error);
}

/// Proves at start-up that the map file can be written (its folder exists
/// and takes files), as the output folder is proved writable.
void PrepareMapFile(const std::string& path) {
  const std::string probe = path + ".tmp";
  {
    std::ofstream out(probe, std::ios::binary);
    if (!out || !(out << "x") || !out.flush()) fwslam::ThrowInputError(path, "the map file cannot be written");
  }
  std::error_code error;
  fs::remove(probe, error);
}

/// Removes the per-map trajectories an earlier run left in the output folder,
/// so that the folder shows this run's maps only.
void RemoveStaleMapTrajectories(const fs::path& dir) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    const bool ours = name.rfind("CameraTrajectory_map", 0) == 0 || name.rfind("KeyFrameTrajectory_map", 0) == 0;
    if (ours && entry.path().extension() == ".txt") fs::remove(entry.path(), error);
  }
}

/// One line rewritten in place on the terminal.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled) {}
  void Update(size_t done, size_t total, const fwslam::System& system, double elapsed_s, bool force) {
    if (!enabled_ || (!force && last_.ElapsedMs() < kProgressInterval_s * kMsPerSecond)) return;
    last_.Restart();
    const auto& frames = system.GetTrackedFrames();
    const size_t keyframes = frames.empty() ? 0 : frames.back().map_keyframes;
    const size_t points = frames.empty() ? 0 : frames.back().map_points;
    const double fps = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
    std::fprintf(stderr, "\rframe %zu/%zu  %5.1f FPS  %-15s  keyframes %zu  map points %zu   ", done, total,
                 fps, fwslam::ToString(system.GetTrackingState()), keyframes, points);
    std::fflush(stderr);
    shown_ = true;
  }
  /// Ends the line so later output starts on a fresh one.
  void Finish() {
    if (shown_) std::fputc('\n', stderr);
    shown_ = false;
  }

 private:
  const bool enabled_;
  bool shown_ = false;
  fwslam::Timer last_;
};

/// --save-frames: writes each preprocessed frame as DIR/frames/NNNNNN.png. A
/// write failure is reported once and ends the saving, not the run (the SLAM
/// outputs still matter more than the frames).
class FrameSaver {
 public:
  /// `pushed` maps push order to the sequence's frame numbers.
  FrameSaver(const fs::path& dir, const std::vector<size_t>& pushed) : dir_(dir), pushed_(pushed) {
    std::error_code error;
    fs::create_directories(dir_, error);
    if (error) fwslam::ThrowInputError(dir_.string(), "cannot create the frames folder (" + error.message() + ")");
  }
  void operator()(const fwslam::PreprocessedFrame& frame) {
    if (failed_) return;
    const size_t index = static_cast<size_t>(frame.index) < pushed_.size() ? pushed_[frame.index] : frame.index;
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu.png", index);
    const std::string path = (dir_ / name).string();
    // Encoded in memory, then written atomically like every output: a full
    // disk leaves no truncated frame behind.
    std::string problem;
    try {
      std::vector<uint8_t> png;
      if (cv::imencode(".png", frame.colour.empty() ? frame.grey : frame.colour, png)) {
        fwslam::WriteFileAtomically(path, {fwslam::ByteSpan{png.data(), png.size()}});
      } else {
        problem = path + ": cannot encode the frame";
      }
    } catch (const cv::Exception& e) {
      problem = path + ": cannot encode the frame (" + e.err + ")";
    } catch (const fwslam::Error& e) {
      problem = e.what();
    }
    if (!problem.empty()) {
      failed_ = true;
      std::cerr << "mono_fw: warning: " << problem << "; --save-frames stops here\n";
    }
  }
  bool Failed() const { return failed_; }

 private:
  const fs::path dir_;
  const std::vector<size_t>& pushed_;
  bool failed_ = false;
};

int Run(const Arguments& args) {
  InstallStopHandlers();
  const fwslam::Settings settings = fwslam::LoadSettings(args.settings);
  PrepareOutputFolder(args.out);
  for (const std::string& warning : settings.warnings) std::cerr << "mono_fw: warning: " << warning << '\n';
  fwslam::SystemSettings system_settings = fwslam::ToSystemSettings(settings);
  system_settings.preprocess.stabilizer_enable &= args.stabilizer;
  system_settings.preprocess.enhancer_enable &= args.enhancer;
  system_settings.preprocess.keep_colour |= args.save_frames;
  // Replayed at the camera's pace, as a live camera: keyframes shed while behind.
  system_settings.system.live_camera |= args.realtime;
  system_settings.system.localization_only |= args.localization;

  const std::string load_map = args.load_map.value_or(system_settings.system.load_atlas_from_file);
  const std::string save_map = args.save_map.value_or(system_settings.system.save_atlas_to_file);
  if (!save_map.empty()) PrepareMapFile(save_map);
  if (system_settings.system.localization_only && load_map.empty()) {
    throw fwslam::Error(args.settings + ": localization mode needs a map (--load-map or System.LoadAtlasFromFile)");
  }

  fwslam::System system(args.vocabulary, system_settings);
  if (!load_map.empty()) {
    const fwslam::Timer load_timer;
    system.LoadAtlas(load_map);
    std::cerr << "mono_fw: loaded " << system.GetAtlas().NumMaps() - 1 << " map(s), "
              << system.GetAtlas().NumKeyFrames() << " keyframes from " << load_map << " in "
              << static_cast<int>(load_timer.ElapsedMs()) << " ms\n";
  }
  const std::unique_ptr<fwslam::ImageSequence> sequence =
      fwslam::ImageSequence::Open(args.sequence, settings.fps);
  for (const std::string& warning : sequence->warnings()) std::cerr << "mono_fw: warning: " << warning << '\n';

  const size_t n = args.max_frames > 0 ? std::min(sequence->size(), static_cast<size_t>(args.max_frames))
                                       : sequence->size();
  fwslam::RunInfo info;
  info.settings_path = args.settings;
  info.vocabulary_path = args.vocabulary;
  info.sequence = sequence->Describe();
  info.stabilizer = system_settings.preprocess.stabilizer_enable;
  info.enhancer = system_settings.preprocess.enhancer_enable;
  info.max_frames = args.max_frames;
  info.live_camera = system_settings.system.live_camera;
  info.sequence_frames = sequence->size();
  info.frames_out_of_order = sequence->FramesOutOfOrder();
  std::optional<FrameSaver> saver;
  if (args.save_frames) {
    saver.emplace(fs::path(args.out) / "frames", info.pushed);
    system.SetPreprocessedFrameObserver([&saver](const fwslam::PreprocessedFrame& frame) { (*saver)(frame); });
  }

  ProgressLine progress(!args.quiet && isatty(STDERR_FILENO) == 1);
  const fwslam::Timer wall;
  // Frames are decoded one ahead, in the prefetcher's thread, while the
  // previous one is tracked.
  fwslam::SequencePrefetcher prefetcher(*sequence, n, kPrefetchFrames);
  // An error in the middle of the run (a frame of another size, a video that
  // fails) ends it like a signal does: what was computed is still written.
  std::string run_error;
  fwslam::RealtimePacer pacer;  // --realtime only.
  info.realtime = args.realtime;
  info.camera_fps = settings.fps;
  while (stop_signal == 0) {
    try {
      std::optional<fwslam::SequencePrefetcher::Item> next = prefetcher.Next();
      if (!next) break;
      const size_t i = next->index;
      const fwslam::ImageSequence::Frame& frame = next->frame;
      if (!frame.ok()) {
        progress.Finish();
        std::cerr << "mono_fw: warning: " << frame.error << "; frame " << i << " skipped\n";
        info.skipped.push_back({i, frame.error});
        continue;
      }
      cv::Mat image;
      try {
        image = settings.ToWorkingSize(frame.image);
      } catch (const fwslam::Error& e) {
        throw fwslam::Error(sequence->FrameName(i) + ": " + e.what());
      }
      if (args.realtime) info.lateness_ms.push_back(pacer.WaitFor(sequence->timestamp(i)));
      info.pushed.push_back(i);  // Before the push: the frame saver looks its number up.
      system.TrackMonocular(image, sequence->timestamp(i));
      progress.Update(i + 1, n, system, wall.ElapsedMs() / kMsPerSecond, i + 1 == n);
    } catch (const std::exception& e) {
      run_error = e.what();
      break;
    }
  }
  progress.Finish();
  if (!run_error.empty()) {
    if (info.pushed.empty()) throw fwslam::Error(run_error);  // Nothing computed yet: a plain input error.
    info.stopped_by = "error";
  }
  if (stop_signal != 0) {
    std::cerr << "mono_fw: " << SignalName(stop_signal) << ": stopping after " << info.pushed.size()
              << " frames, writing the outputs\n";
    info.stopped_by = SignalName(stop_signal);
  }
  system.Shutdown();
  info.wall_s = wall.ElapsedMs() / kMsPerSecond;

  const fs::path out(args.out);
  // Each output is written on its own: one that fails (a full disk, a folder
  // made read-only) is reported and the others are still written.
  std::vector<std::string> write_errors;
  std::vector<std::string> written;
  const auto write = [&](const fs::path& path, const std::function<void(const std::string&)>& step) {
    try {
      step(path.string());
      written.push_back(path.string());
    } catch (const std::exception& e) {
      write_errors.push_back(e.what());
    }
  };
  // The map with the most frames is the main trajectory; every other map
  // with keyframes gets files of its own (<name>_map<ID>.txt).
  const fwslam::MapId main_map = system.MainMapId();
  RemoveStaleMapTrajectories(out);
  write(out / "CameraTrajectory.txt",
        [&](const std::string& path) { fwslam::WriteTumTrajectory(path, system.GetTrajectory(main_map)); });
  write(out / "KeyFrameTrajectory.txt",
        [&](const std::string& path) { fwslam::WriteTumTrajectory(path, system.GetKeyFrameTrajectory(main_map)); });
  for (const std::shared_ptr<fwslam::Map>& map : system.GetAtlas().GetAllMaps()) {
    if (map->Id() == main_map || map->NumKeyFrames() == 0) continue;
    const std::string suffix = "_map" + std::to_string(map->Id().value()) + ".txt";
    write(out / ("CameraTrajectory" + suffix),
          [&](const std::string& path) { fwslam::WriteTumTrajectory(path, system.GetTrajectory(map->Id())); });
    write(out / ("KeyFrameTrajectory" + suffix),
          [&](const std::string& path) { fwslam::WriteTumTrajectory(path, system.GetKeyFrameTrajectory(map->Id())); });
  }
  write(out / "MapPoints.ply", [&](const std::string& path) {
    fwslam::WritePointCloudPly(path, system.Snapshot(main_map).points,
                               "FW-ORB-SLAM map points of the main map (most frames), world frame");
  });
  const fwslam::RunSummary summary = fwslam::SummarizeRun(system, info);
  write(out / "stats.json",
        [&](const std::string& path) { fwslam::WriteRunStatsJson(path, system, info, summary); });
  // The map file last (the largest): the other outputs are written even when it fails.
  if (!save_map.empty()) write(save_map, [&](const std::string& path) { system.SaveAtlas(path); });

  for (const std::string& warning : fwslam::ScaleWarnings(summary)) std::cerr << "mono_fw: warning: " << warning << '\n';
  std::cout << "sequence    " << info.sequence << '\n' << fwslam::FormatRunSummary(summary);
  std::cout << "outputs    ";
  for (const std::string& path : written) std::cout << ' ' << path;
  std::cout << (saver ? " " + (out / "frames").string() + "/" : "") << '\n';
  for (const std::string& error : write_errors) std::cerr << "mono_fw: " << error << '\n';
  if (!run_error.empty()) {
    std::cerr << "mono_fw: " << run_error << "; stopped after " << info.pushed.size()
              << " frames, their outputs are written\n";
    return kExitFailure;
  }
  if (!write_errors.empty()) return kExitFailure;
  const int signal = stop_signal;
  return signal != 0 ? kExitSignalBase + signal : 0;
}

}  // namespace

int main(int argc, char** argv) {
  fwslam::KeepFreedHeapMemory();
  // mono_fw reports unreadable frames itself, one line naming the file;
  // OpenCV's own decoder warnings would only repeat them.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  // Likewise FFmpeg's messages about a file it cannot open (AV_LOG_QUIET is
  // -8); read by OpenCV when it first opens a video; a user's setting wins.
  setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
  Arguments args;
  try {
    args = Parse(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "mono_fw: " << e.what() << '\n' << kUsage;
    return kExitUsage;
  }
  if (args.help) {
    std::cout << kUsage;
    return 0;
  }
  try {
    return Run(args);
  } catch (const std::exception& e) {
    std::cerr << "mono_fw: " << e.what() << '\n';
    return kExitFailure;
  }
}
