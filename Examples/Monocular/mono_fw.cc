// mono_fw: FW-ORB-SLAM on a monocular sequence, ORB-SLAM3's mono examples'
// argument order (vocabulary, settings, sequence). See kUsage below.
//
// Runs System over every frame, then writes the trajectories, the map points
// and stats.json into the output folder. Ctrl-C (SIGINT) or SIGTERM stops the
// loop after the current frame; the frames the stabilizer still holds are
// tracked and everything is written, then the exit status tells the signal.

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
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
#include "fwslam/app/front_end_record.h"
#include "fwslam/app/html_report.h"
#include "fwslam/app/run_stats.h"
#include "fwslam/io/sequence_prefetcher.h"
#include "fwslam/config/settings.h"
#include "fwslam/config/system_settings.h"
#include "fwslam/slam/system.h"
#include "fwslam/viewer/viewer.h"
#include "mono_fw_outputs.h"

namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: mono_fw VOCABULARY SETTINGS SEQUENCE [--out DIR] [--no-stabilizer] [--no-enhancer]\n"
    "               [--max-frames N] [--realtime] [--save-frames] [--load-map FILE]\n"
    "               [--save-map FILE] [--localization] [--viewer [HOST:]PORT]\n"
    "               [--viewer-hold SECONDS] [--no-report] [--quiet]\n"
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
    "  --viewer [HOST:]PORT  serve a live web viewer of the run (the maps in 3D, the current\n"
    "                   frame) on HOST:PORT; HOST 127.0.0.1 unless given, PORT 0: any free\n"
    "                   port; the address is printed on stderr. Read-only.\n"
    "  --viewer-hold SECONDS  after the run, keep serving the final map this long (Ctrl-C ends it)\n"
    "  --no-report      do not write DIR/report.html\n"
    "  --quiet          no progress line (it is shown only when stderr is a terminal)\n"
    "\n"
    "Writes DIR/CameraTrajectory.txt (TUM, real camera pose of every frame tracked in the map\n"
    "with the most frames), DIR/KeyFrameTrajectory.txt (TUM), DIR/MapPoints.ply (ASCII, world\n"
    "frame), DIR/stats.json (per frame and summary) and, for every other map of the run,\n"
    "DIR/CameraTrajectory_map<ID>.txt and DIR/KeyFrameTrajectory_map<ID>.txt, and\n"
    "DIR/report.html (scripts/report.py: plots of the run, with the sequence's groundtruth.txt\n"
    "or gps.csv when it has one; DIR/report_frames/ holds its frame pairs). A frame that\n"
    "cannot be decoded is reported and skipped. Ctrl-C or SIGTERM stops after the current\n"
    "frame and still writes every output (a second Ctrl-C, a second or more later, aborts at\n"
    "once, without them).\n"
    "\n"
    "Exit status: 0 done, 1 bad input or failure (one line on stderr naming the file),\n"
    "2 bad command line, 130 stopped by SIGINT (Ctrl-C), 143 stopped by SIGTERM.\n";

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitSignalBase = 128;  ///< Shell convention: 128 + signal number.
constexpr size_t kPrefetchFrames = 2;        ///< Decoded frames waiting ahead of the tracker.
constexpr double kMsPerSecond = 1000.0;

// The only global state: written by the signal handler only, read by
// the frame loop (sig_atomic_t is what a handler may write), and the stop
// pipe the handler writes to (made once, by InstallStopHandlers).
volatile std::sig_atomic_t stop_signal = 0;
volatile std::sig_atomic_t first_signal_s = 0;  ///< CLOCK_MONOTONIC seconds of the first signal.
/// The write end of a pipe the handler writes a byte to, so that a wait
/// (--viewer-hold) ends at a signal without polling; -1 until made.
volatile std::sig_atomic_t stop_pipe_write = -1;

int stop_pipe_read = -1;  ///< The read end (main thread only).

/// Waits up to `seconds` or until a stop signal (one that came earlier counts).
void WaitForStopSignal(double seconds) {
  if (stop_signal != 0 || stop_pipe_read < 0) return;
  pollfd fd{stop_pipe_read, POLLIN, 0};
  const fwslam::Timer waited;
  for (;;) {
    const double left_ms = seconds * 1000.0 - waited.ElapsedMs();
    if (left_ms <= 0 || stop_signal != 0) return;
    const int ready = poll(&fd, 1, static_cast<int>(std::min(left_ms, 1e9)));
    if (ready != 0 && !(ready < 0 && errno == EINTR)) return;  // A signal's byte, or an error.
  }
}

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
    if (stop_pipe_write >= 0) {
      const char byte = 1;
      [[maybe_unused]] const ssize_t written = write(stop_pipe_write, &byte, 1);
    }
  } else if (now.tv_sec - first_signal_s > kSecondSignalAfter_s) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

void InstallStopHandlers() {
  int ends[2];
  if (stop_pipe_read < 0 && pipe2(ends, O_CLOEXEC | O_NONBLOCK) == 0) {
    stop_pipe_read = ends[0];
    stop_pipe_write = ends[1];
  }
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

/// A bad value of an option whose mistake one line says in full (--viewer):
/// reported without the usage text.
class ValueError : public UsageError {
 public:
  using UsageError::UsageError;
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
  bool report = true;
  bool help = false;
  bool localization = false;
  std::optional<std::string> load_map;  ///< Set: wins over System.LoadAtlasFromFile.
  std::optional<std::string> save_map;  ///< Set: wins over System.SaveAtlasToFile.
  std::optional<fwslam::ViewerAddress> viewer;  ///< --viewer.
  double viewer_hold_s = 0.0;                   ///< --viewer-hold.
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

double ParseSeconds(const std::string& option, const std::string& text) {
  size_t used = 0;
  double value = -1;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !(value >= 0) || !std::isfinite(value)) {
    throw ValueError(option + ": expected seconds >= 0, got '" + text + "'");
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
    } else if (arg == "--viewer") {
      try {
        args.viewer = fwslam::ParseViewerAddress(value());
      } catch (const UsageError&) {
        throw;
      } catch (const fwslam::Error& e) {
        throw ValueError("--viewer " + std::string(e.what()));
      }
    } else if (arg == "--viewer-hold") {
      args.viewer_hold_s = ParseSeconds(arg, value());
    } else if (arg == "--no-report") {
      args.report = false;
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
  if (args.viewer_hold_s > 0 && !args.viewer) throw ValueError("--viewer-hold needs --viewer");
  return args;
}

using fwslam::mono_fw::FormatViewerStatistics;
using fwslam::mono_fw::FrameSaver;
using fwslam::mono_fw::kPython;
using fwslam::mono_fw::kReportFrames;
using fwslam::mono_fw::PrepareMapFile;
using fwslam::mono_fw::PrepareOutputFolder;
using fwslam::mono_fw::ProgressLine;
using fwslam::mono_fw::RemoveStaleMapTrajectories;
using fwslam::mono_fw::ReportReference;
using fwslam::mono_fw::ReportScript;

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
  info.sequence_path = args.sequence;
  info.frames_out_of_order = sequence->FramesOutOfOrder();
  std::optional<FrameSaver> saver;
  if (args.save_frames) saver.emplace(fs::path(args.out) / "frames", info.pushed);
  // The report's front-end figures and a few frame pairs (a quarter, half and
  // three quarters in).
  fwslam::FrontEndRecorder::Options recorder_options;
  for (const double at : {0.25, 0.5, 0.75}) recorder_options.pair_frames.push_back(static_cast<int>(at * n));
  fwslam::FrontEndRecorder recorder(*system_settings.camera, system_settings.preprocess.stabilizer_enable,
                                    recorder_options);
  info.front_end = &recorder;
  system.SetPreprocessedFrameObserver([&saver, &recorder](const fwslam::PreprocessedFrame& frame) {
    recorder.OnPreprocessed(frame);
    if (saver) (*saver)(frame);
  });

  // The viewer binds its port before the first frame: a port in use is an
  // error before any work.
  std::optional<fwslam::Viewer> viewer;
  if (args.viewer) {
    fwslam::ViewerOptions viewer_options;
    viewer_options.address = *args.viewer;
    try {
      viewer.emplace(viewer_options, system);
    } catch (const fwslam::Error& e) {
      throw fwslam::Error(std::string("--viewer: ") + e.what());
    }
    std::cerr << "mono_fw: viewer at " << viewer->Url()
              << (args.viewer->IsLoopback() ? "" : " (served to the network; read-only)") << '\n';
    system.SetTrackedFrameObserver([&viewer](const fwslam::TrackedFrameView& view) { viewer->OnTrackedFrame(view); });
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
      recorder.OnInput(static_cast<int>(info.pushed.size()), image);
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
  if (viewer) viewer->Finish(info.stopped_by.empty() ? "finished" : "stopped by " + info.stopped_by);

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
  try {
    info.frame_pairs = fwslam::WriteFramePairs(args.out, kReportFrames, recorder, info);
    if (!info.frame_pairs.empty()) written.push_back((out / kReportFrames).string() + "/");
  } catch (const std::exception& e) {
    write_errors.push_back(e.what());
  }
  const fwslam::RunSummary summary = fwslam::SummarizeRun(system, info);
  const size_t errors_before_stats = write_errors.size();
  write(out / "stats.json",
        [&](const std::string& path) { fwslam::WriteRunStatsJson(path, system, info, summary); });
  // The report is made from stats.json: without this run's, it would show a previous run's.
  if (args.report && write_errors.size() > errors_before_stats) {
    write_errors.push_back((out / "report.html").string() + ": not written (its stats.json could not be written)");
  } else if (args.report) {
    const fwslam::HtmlReportResult report =
        fwslam::WriteHtmlReport(kPython, ReportScript(), args.out, ReportReference(args.sequence));
    if (report.status == fwslam::HtmlReportResult::Status::kWritten) {
      written.push_back((out / "report.html").string());
    } else if (report.status == fwslam::HtmlReportResult::Status::kUnavailable) {
      std::cerr << "mono_fw: warning: report.html not written: " << report.message << '\n';
    } else {
      write_errors.push_back((out / "report.html").string() + ": " + report.message);
    }
  }
  // The map file last (the largest): the other outputs are written even when it fails.
  if (!save_map.empty()) write(save_map, [&](const std::string& path) { system.SaveAtlas(path); });

  for (const std::string& warning : fwslam::ScaleWarnings(summary)) std::cerr << "mono_fw: warning: " << warning << '\n';
  std::cout << "sequence    " << info.sequence << '\n' << fwslam::FormatRunSummary(summary);
  std::cout << "outputs    ";
  for (const std::string& path : written) std::cout << ' ' << path;
  std::cout << (saver ? " " + (out / "frames").string() + "/" : "") << '\n';
  if (viewer) std::cout << FormatViewerStatistics(viewer->Statistics());
  for (const std::string& error : write_errors) std::cerr << "mono_fw: " << error << '\n';
  int status = 0;
  if (!run_error.empty()) {
    std::cerr << "mono_fw: " << run_error << "; stopped after " << info.pushed.size()
              << " frames, their outputs are written\n";
    status = kExitFailure;
  } else if (!write_errors.empty()) {
    status = kExitFailure;
  } else if (stop_signal != 0) {
    status = kExitSignalBase + stop_signal;
  }
  // The hold only for a run that was not stopped: a Ctrl-C during it ends the
  // wait, not the run, so the exit status stays the run's.
  if (viewer && args.viewer_hold_s > 0 && stop_signal == 0) {
    std::cerr << "mono_fw: viewer: serving the final map at " << viewer->Url() << " for " << args.viewer_hold_s
              << " s (Ctrl-C ends it)\n";
    WaitForStopSignal(args.viewer_hold_s);
  }
  return status;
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
  } catch (const ValueError& e) {
    std::cerr << "mono_fw: " << e.what() << '\n';
    return kExitUsage;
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
