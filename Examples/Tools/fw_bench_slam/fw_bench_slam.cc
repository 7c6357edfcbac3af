// fw_bench_slam: timing figures of the SLAM pipeline on a rendered sequence
// (not a test). Runs the System in its threaded mode, as a camera would feed
// it, and prints per-frame medians and means by stage (preprocess, extract,
// track, total), the tracking frame rate, local-mapping time per keyframe,
// the frame the map was initialized at, and the tracked fraction. Wall times grow when other processes share the
// cores, so the tracking thread's CPU time and the process CPU time are
// printed too, as is each thread's CPU time per frame (caller = tracking,
// fw_preprocess and fw_extract = the pipeline stages, fw_mapping, fw_loop,
// unnamed = OpenCV's workers) and the minor page faults per frame.
//
//   fw_synth --preset straight --seconds 4 --width 1920 --height 1080 --out /tmp/seq1080
//   fw_bench_slam /tmp/seq1080 --features 2000
//   fw_synth --preset straight --seconds 10 --width 640 --height 480 --out /tmp/seq480
//   fw_bench_slam /tmp/seq480 --features 1000
//
// Options: --features N (ORBextractor.nFeatures), --no-frontend, --pipeline /
// --no-pipeline (System.pipelinePreprocessing and System.pipelineExtraction on
// or off, default the sequence's settings: on unless they say otherwise; the
// front-end and ORB extraction each in a thread of its own), --deterministic,
// --default-malloc, --opencv-threads T (cv::setNumThreads before the run; 1 runs
// every cv::parallel_for_ body in the thread that calls it, so no OpenCV
// workers run), --max-frames N (the first N frames; e.g. for a
// run under valgrind --tool=callgrind), --realtime (frames handed at the
// camera's rate, as a live camera would: prints how late the frames were
// taken, so whether tracking and mapping keep up with the camera; sets
// System.liveCamera, as mono_fw --realtime does; without it
// every frame is handed as soon as the previous call returns),
// --background-nice N (System.backgroundThreadNice), --trajectory
// FILE (the TUM trajectory, for scripts/evaluate_ate.py --gt), --json FILE
// (the printed figures, machine-readable: scripts/benchmark_slam.sh reads them).
//
// By default the bench keeps freed heap memory in the process
// (fwslam::KeepFreedHeapMemory, as mono_fw does); --default-malloc measures
// glibc's defaults.

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <ctime>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "fwslam/core/error.h"
#include "fwslam/core/heap.h"
#include "fwslam/core/realtime_pacer.h"
#include "fwslam/io/image_sequence.h"
#include "fwslam/io/json_writer.h"
#include "fwslam/config/settings.h"
#include "fwslam/config/system_settings.h"
#include "fwslam/slam/system.h"
#include "thread_cpu.h"

namespace {

/// CPU time of the calling thread, ms: unlike wall time it does not grow when
/// other processes share the cores.
double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

long MinorPageFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

double ProcessCpuS() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

/// What a run measured: printed, and written with --json.
struct Figures {
  std::string sequence;
  size_t frames = 0;
  int width = 0, height = 0;
  double fps = 0.0;  ///< The camera's.
  int features = 0;
  bool frontend = true, pipelined = false, deterministic = false, realtime = false, default_malloc = false;
  int background_nice = 0, opencv_threads = 0;
  fwslam::StageStatistics tracking, mapping;  ///< Per frame; per keyframe.
  double tracking_s = 0.0;                    ///< Wall time until the last frame returned.
  double total_s = 0.0;                       ///< The same with the shutdown.
  double call_median_ms = 0.0;                ///< What the caller waits per frame.
  double tracking_cpu_median_ms = 0.0, tracking_cpu_s = 0.0, process_cpu_s = 0.0;
  std::optional<fwslam::LatenessSummary> lateness;  ///< --realtime only.
  std::map<std::string, double> cpu_by_thread;       ///< CPU seconds by thread name.
  double faults_per_frame = 0.0;
  size_t keyframes_mapped = 0, keyframes_in_map = 0, tracked = 0, maps = 0;
  int first_tracked = -1, initializations = 0;

  double WallFps() const { return frames / tracking_s; }
  double MedianStageSum() const {
    return tracking.Median("preprocess") + tracking.Median("extract") + tracking.Median("track");
  }
};

void Print(const Figures& f) {
  std::printf(
      "sequence %s: %zu frames %dx%d, %d features, front-end %s%s, %s mode, background nice %d, %s, %s malloc, "
      "%d OpenCV threads\n",
      f.sequence.c_str(), f.frames, f.width, f.height, f.features, f.frontend ? "on" : "off",
      f.pipelined ? " (pipelined)" : "", f.deterministic ? "deterministic" : "threaded", f.background_nice,
      f.realtime ? "frames at the camera's rate" : "frames as fast as taken", f.default_malloc ? "default" : "keep-freed",
      f.opencv_threads);
  for (const char* stage : {"preprocess", "extract", "track"}) {
    std::printf("tracking %-12s median %8.2f ms  mean %8.2f ms per frame\n", stage, f.tracking.Median(stage),
                f.tracking.Mean(stage));
  }
  std::printf("tracking %-12s median %8.2f ms  (%.1f FPS); wall %.2f s for %.2f s of video (%.1f FPS)\n", "total",
              f.MedianStageSum(), 1000.0 / f.MedianStageSum(), f.tracking_s, f.frames / f.fps, f.WallFps());
  // With --pipeline the sum of the stages is a frame's latency; the call,
  // which overlaps the next frame's front-end, sets the frame rate.
  std::printf("TrackMonocular call  median %8.2f ms  (%.1f FPS) wall per frame\n", f.call_median_ms,
              1000.0 / f.call_median_ms);
  std::printf(
      "tracking thread CPU  median %8.2f ms per frame (%.1f FPS on one core); process CPU %.2f s "
      "(tracking + mapping) = %.2f ms per frame\n",
      f.tracking_cpu_median_ms, 1000.0 / f.tracking_cpu_median_ms, f.process_cpu_s,
      1000.0 * f.process_cpu_s / f.frames);
  if (f.lateness) {
    // Lateness that grows to the end means the system does not keep up;
    // bounded lateness means it does.
    const fwslam::LatenessSummary& late = *f.lateness;
    std::printf(
        "realtime at %.1f FPS: frames taken late by median %.2f ms, max %.2f ms (a camera buffer of %d frames "
        "drops none); %d of %zu more than a frame period late; last frame %.2f ms late\n",
        f.fps, late.median_ms, late.max_ms, late.camera_buffer_frames, late.frames_over_a_period, f.frames,
        late.last_ms);
  }
  // Everything but the tracking thread: the pipeline stages (when on), local
  // mapping and loop closing, and OpenCV's workers (split by thread below).
  const double other_s = f.process_cpu_s - f.tracking_cpu_s;
  std::printf(
      "other threads CPU    %.2f s (stages, mapping, OpenCV workers) = %.2f ms per frame, %.2f ms per mapped keyframe\n",
      other_s, 1000.0 * other_s / f.frames, f.keyframes_mapped > 0 ? 1000.0 * other_s / f.keyframes_mapped : 0.0);
  // "caller" tracks (and runs the stages inline when not pipelined);
  // "unnamed" are OpenCV's workers.
  std::printf("CPU per frame by thread (until the last frame returned):");
  for (const auto& [name, cpu_s] : f.cpu_by_thread) std::printf(" %s %.2f ms", name.c_str(), 1000.0 * cpu_s / f.frames);
  std::printf("\nminor page faults    %.0f per frame\n", f.faults_per_frame);
  for (const std::string& stage : f.mapping.Stages()) {
    std::printf("mapping  %-14s median %8.2f ms  mean %8.2f ms per keyframe\n", stage.c_str(), f.mapping.Median(stage),
                f.mapping.Mean(stage));
  }
  // When the map starts: a late initialization loses the flight's first
  // second (ORB-SLAM3 needs a few frames of parallax too).
  std::printf("initialized at frame %d (first tracked frame), %d initializations, %zu maps\n", f.first_tracked,
              f.initializations, f.maps);
  std::printf("keyframes mapped %zu, in map %zu; tracked %zu of %zu frames (%.1f %%); shutdown wait %.2f s\n",
              f.keyframes_mapped, f.keyframes_in_map, f.tracked, f.frames, 100.0 * f.tracked / f.frames,
              f.total_s - f.tracking_s);
}

/// `out` was opened on `path` before the run, so a bad path fails first.
void WriteJson(const Figures& f, std::ofstream& out, const std::string& path) {
  fwslam::JsonWriter json(out);
  json.BeginObject();
  json.Field("sequence", f.sequence).Field("frames", f.frames).Field("width", f.width).Field("height", f.height);
  json.Field("camera_fps", f.fps).Field("features", f.features).Field("frontend", f.frontend);
  json.Field("pipelined", f.pipelined).Field("deterministic", f.deterministic).Field("realtime", f.realtime);
  json.Field("background_nice", f.background_nice).Field("opencv_threads", f.opencv_threads);
  auto medians = [&](const std::string& key, const fwslam::StageStatistics& stats) {
    json.Key(key).BeginObject();
    for (const std::string& stage : stats.Stages()) json.Field(stage, stats.Median(stage));
    json.EndObject();
  };
  medians("tracking_median_ms", f.tracking);
  json.Field("wall_s", f.tracking_s).Field("wall_fps", f.WallFps()).Field("call_median_ms", f.call_median_ms);
  json.Field("tracking_cpu_median_ms", f.tracking_cpu_median_ms);
  json.Field("process_cpu_ms_per_frame", 1000.0 * f.process_cpu_s / f.frames);
  json.Key("cpu_ms_per_frame_by_thread").BeginObject();
  for (const auto& [name, cpu_s] : f.cpu_by_thread) json.Field(name, 1000.0 * cpu_s / f.frames);
  json.EndObject();
  json.Field("minor_page_faults_per_frame", f.faults_per_frame);
  if (f.lateness) {
    json.Key("lateness_ms").BeginObject();
    json.Field("median", f.lateness->median_ms).Field("max", f.lateness->max_ms).Field("last", f.lateness->last_ms);
    json.Field("frames_over_a_period", f.lateness->frames_over_a_period);
    json.EndObject();
  } else {
    json.Key("lateness_ms").Null();
  }
  medians("mapping_median_ms", f.mapping);
  json.Field("keyframes_mapped", f.keyframes_mapped).Field("keyframes_in_map", f.keyframes_in_map);
  json.Field("tracked", f.tracked).Field("first_tracked", f.first_tracked);
  json.Field("initializations", f.initializations).Field("maps", f.maps);
  json.Field("shutdown_wait_s", f.total_s - f.tracking_s);
  json.EndObject();
  out << '\n';
  if (!out) throw fwslam::Error(path + ": cannot write the JSON file");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string dir;
    int features = 0;
    bool frontend = true;
    bool deterministic = false;
    std::optional<bool> pipeline;  // Unset: the settings' (default on).
    bool default_malloc = false;
    int opencv_threads = -1;  // -1: OpenCV's default.
    size_t max_frames = 0;    // 0: every frame.
    bool realtime = false;
    int background_nice = 0;
    std::string trajectory_path;
    std::string json_path;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--features" && i + 1 < argc)
        features = std::stoi(argv[++i]);
      else if (arg == "--no-frontend")
        frontend = false;
      else if (arg == "--pipeline")
        pipeline = true;
      else if (arg == "--no-pipeline")
        pipeline = false;
      else if (arg == "--deterministic")
        deterministic = true;
      else if (arg == "--default-malloc")
        default_malloc = true;
      else if (arg == "--opencv-threads" && i + 1 < argc)
        opencv_threads = std::stoi(argv[++i]);
      else if (arg == "--max-frames" && i + 1 < argc)
        max_frames = static_cast<size_t>(std::stoul(argv[++i]));
      else if (arg == "--realtime")
        realtime = true;
      else if (arg == "--background-nice" && i + 1 < argc)
        background_nice = std::stoi(argv[++i]);
      else if (arg == "--trajectory" && i + 1 < argc)
        trajectory_path = argv[++i];
      else if (arg == "--json" && i + 1 < argc)
        json_path = argv[++i];
      else if (!arg.empty() && arg[0] != '-')
        dir = arg;
      else
        throw fwslam::Error("fw_bench_slam: unknown option " + arg);
    }
    if (dir.empty())
      throw fwslam::Error(
          "usage: fw_bench_slam SEQUENCE [--features N] [--no-frontend] [--pipeline | --no-pipeline] [--deterministic] [--default-malloc] "
          "[--opencv-threads T] [--max-frames N] [--realtime] [--background-nice N] [--trajectory FILE] [--json FILE]");
    std::ofstream json_out;
    if (!json_path.empty()) {
      json_out.open(json_path);
      if (!json_out) throw fwslam::Error(json_path + ": cannot create the JSON file");
    }
    if (!default_malloc) fwslam::KeepFreedHeapMemory();
    if (opencv_threads >= 0) cv::setNumThreads(opencv_threads);
    // OpenCV starts its workers at the first parallel loop, and a Linux thread
    // inherits its creator's name: started here they keep the process name
    // ("unnamed" below) instead of the name of whichever stage ran one first.
    cv::parallel_for_(cv::Range(0, std::max(1, cv::getNumThreads())), [](const cv::Range&) {});

    const fwslam::Settings settings = fwslam::LoadSettings(dir + "/camera.yaml");
    fwslam::SystemSettings system_settings = fwslam::ToSystemSettings(settings);
    if (features > 0) system_settings.orb.num_features = features;
    system_settings.system.deterministic = deterministic;
    if (pipeline) {
      system_settings.system.pipeline_preprocessing = *pipeline;
      system_settings.system.pipeline_extraction = *pipeline;
    }
    const bool pipelined = system_settings.system.pipeline_preprocessing || system_settings.system.pipeline_extraction;
    system_settings.system.live_camera = realtime;
    system_settings.system.background_thread_nice = background_nice;
    system_settings.preprocess.stabilizer_enable = frontend;
    system_settings.preprocess.enhancer_enable = frontend;
    fwslam::ApplyDerivedOptions(&system_settings);  // After the System.* edits above.

    const std::unique_ptr<fwslam::ImageSequence> sequence = fwslam::ImageSequence::Open(dir, settings.fps);
    // Decoding is not part of the pipeline: read every frame first.
    std::vector<cv::Mat> images;
    const size_t num_frames = max_frames > 0 ? std::min(max_frames, sequence->size()) : sequence->size();
    for (size_t i = 0; i < num_frames; ++i) {
      fwslam::ImageSequence::Frame frame = sequence->Read(i);
      if (!frame.ok()) throw fwslam::Error(frame.error);
      images.push_back(settings.ToWorkingSize(frame.image));
    }
    fwslam::System system("", system_settings);
    fwslam::Timer wall;
    const double cpu_start_s = ProcessCpuS();
    const std::map<int, fwslam_bench::ThreadCpu> threads_before = fwslam_bench::ReadThreadCpu();
    const long faults_before = MinorPageFaults();
    std::vector<double> tracking_cpu_ms;
    std::vector<double> call_wall_ms;  // What the caller waits per frame.
    std::vector<double> lateness_ms;   // --realtime: frame handed after its time by this much.
    fwslam::RealtimePacer pacer;
    for (size_t i = 0; i < images.size(); ++i) {
      if (realtime) lateness_ms.push_back(pacer.WaitFor(sequence->timestamp(i)));
      const double before = ThreadCpuMs();
      fwslam::Timer call;
      system.TrackMonocular(images[i], sequence->timestamp(i));
      call_wall_ms.push_back(call.ElapsedMs());
      tracking_cpu_ms.push_back(ThreadCpuMs() - before);
    }
    Figures f;
    f.tracking_s = wall.ElapsedMs() / 1000.0;
    // Fresh memory costs a page fault per 4 KB on first touch (~5 us each on
    // the benchmark machine): a per-frame buffer allocated anew shows here.
    f.faults_per_frame = static_cast<double>(MinorPageFaults() - faults_before) / images.size();
    // Before Shutdown, while every thread of the System still exists; what
    // local mapping does after the last frame is not in it.
    f.cpu_by_thread = fwslam_bench::CpuByName(threads_before, fwslam_bench::ReadThreadCpu());
    system.Shutdown();
    f.total_s = wall.ElapsedMs() / 1000.0;
    f.process_cpu_s = ProcessCpuS() - cpu_start_s;

    f.sequence = dir;
    f.frames = images.size();
    f.width = settings.width;
    f.height = settings.height;
    f.fps = settings.fps;
    f.features = system_settings.orb.num_features;
    f.frontend = frontend;
    f.pipelined = pipelined;
    f.deterministic = deterministic;
    f.background_nice = background_nice;
    f.realtime = realtime;
    f.default_malloc = default_malloc;
    f.opencv_threads = cv::getNumThreads();
    const fwslam::SystemSummary summary = system.Summary();
    f.tracking = summary.tracking;
    f.mapping = summary.mapping;
    f.call_median_ms = fwslam::Median(call_wall_ms);
    f.tracking_cpu_median_ms = fwslam::Median(tracking_cpu_ms);
    for (const double ms : tracking_cpu_ms) f.tracking_cpu_s += ms / 1000.0;
    if (!lateness_ms.empty()) f.lateness = fwslam::SummarizeLateness(lateness_ms, settings.fps);
    f.keyframes_mapped = summary.keyframes_mapped;
    f.keyframes_in_map = summary.active_keyframes;
    f.tracked = system.GetTrajectory().size();
    f.first_tracked = summary.first_tracked_index;
    f.initializations = summary.initializations;
    f.maps = summary.maps;
    Print(f);
    if (!json_path.empty()) WriteJson(f, json_out, json_path);
    if (!trajectory_path.empty()) system.SaveTrajectoryTUM(trajectory_path);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
