// fw_bench_preprocess [--frames N] [--threads T] [--colour | --colour-input] [--flow-width W] [--settings FILE]
// Per-stage time per frame of the preprocessing front-end (flow, fit, fft,
// remap, enhance, colour) at 1920x1080 and 640x480 on synthetic jittered
// frames, or with --settings at that file's camera and front-end
// configuration (e.g. config/fw_1920x1080.yaml). Prints figures; not a test. One OpenCV thread by default (the
// 10 ms / 1080p target is for one core). The "wall" column is the chain's
// own StageTimes (wall clock); on a shared, loaded machine wall time
// overstates the cost, so the "cpu" column gives each stage's thread CPU
// time, measured on the stage's component run alone on the same frames, and
// "chain" the thread CPU time of the whole chain per frame.
// --colour: colour frames in, grey and colour out (the colour stage runs);
// --colour-input: colour frames in, grey out (a colour camera feeding SLAM).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <map>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/core/timer.h"
#include "fwslam/config/settings.h"
#include "fwslam/preprocess/preprocessor.h"

namespace {

constexpr int kWarmupFrames = 5;  // Not measured: allocation, the first flow.
constexpr double kFps = 30.0;     // Frame rate of the built-in cameras' frames.

double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

struct Options {
  int frames = 120;
  int threads = 1;
  bool colour = false;        // Colour frames in, colour output too.
  bool colour_input = false;  // Colour frames in, grey output only.
  int flow_width = 0;  // 0: the StabilizerConfig default.
  std::string settings;  // Empty: the built-in cameras and default configuration.
};

Options Parse(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--frames" && i + 1 < argc) {
      options.frames = std::stoi(argv[++i]);
    } else if (arg == "--threads" && i + 1 < argc) {
      options.threads = std::stoi(argv[++i]);
    } else if (arg == "--flow-width" && i + 1 < argc) {
      options.flow_width = std::stoi(argv[++i]);
    } else if (arg == "--settings" && i + 1 < argc) {
      options.settings = argv[++i];
    } else if (arg == "--colour") {
      options.colour = true;
    } else if (arg == "--colour-input") {
      options.colour_input = true;
    } else {
      throw fwslam::Error("fw_bench_preprocess: unknown argument '" + arg +
                          "' (usage: fw_bench_preprocess [--frames N] [--threads T] [--colour | --colour-input] [--flow-width W] "
                          "[--settings FILE])");
    }
  }
  if (options.frames < 10) throw fwslam::Error("fw_bench_preprocess: --frames must be >= 10");
  if (options.colour && options.colour_input)
    throw fwslam::Error("fw_bench_preprocess: --colour and --colour-input exclude each other");
  return options;
}

// A textured BGR scene shifted and rotated by an 8 Hz pitch-like jitter.
cv::Mat Texture(cv::Size size) {
  cv::RNG rng(3);
  cv::Mat texture(size, CV_8UC3, cv::Scalar(90, 110, 100));
  const int count = size.area() / 900;
  for (int i = 0; i < count; ++i) {
    const cv::Point c(rng.uniform(0, size.width), rng.uniform(0, size.height));
    const cv::Scalar colour(rng.uniform(20, 235), rng.uniform(20, 235), rng.uniform(20, 235));
    const int r = rng.uniform(3, std::max(4, size.width / 40));
    if (i % 2) cv::circle(texture, c, r, colour, cv::FILLED);
    else cv::rectangle(texture, c, c + cv::Point(r, r), colour, cv::FILLED);
  }
  return texture;
}

// Thread CPU time of one call, milliseconds.
template <typename F>
double CpuMs(F&& f) {
  const double start = ThreadCpuMs();
  f();
  return ThreadCpuMs() - start;
}

void Bench(const fwslam::CameraModel& camera, fwslam::PreprocessorConfig config, double fps, const Options& options) {
  const int width = camera.width, height = camera.height;
  config.keep_colour = options.colour;
  if (options.flow_width > 0) config.stabilizer.flow_width_px = options.flow_width;
  const cv::Mat texture = Texture(cv::Size(width * 5 / 4, height * 5 / 4));
  std::vector<cv::Mat> frames;
  for (int i = 0; i < options.frames; ++i) {
    const double t = i / fps;
    const double dy = 0.05 * height * std::sin(2 * CV_PI * 8.0 * t);
    const cv::Mat A = (cv::Mat_<double>(2, 3) << 1, 0, -width / 8.0 + 2.0 * i, 0, 1, -height / 8.0 + dy);
    cv::Mat frame;
    cv::warpAffine(texture, frame, A, cv::Size(width, height), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    if (!options.colour && !options.colour_input) cv::cvtColor(frame, frame, cv::COLOR_BGR2GRAY);
    frames.push_back(frame);
  }
  // What the chain hands its stabilizer: without a colour output, grey.
  std::vector<cv::Mat> stabilizer_frames = frames;
  if (options.colour_input)
    for (cv::Mat& frame : stabilizer_frames) cv::cvtColor(frame, frame, cv::COLOR_BGR2GRAY);
  auto measured = [&](int i) { return i >= kWarmupFrames; };

  // 1. The whole chain: wall-clock stage times (StageTimes) and the thread
  //    CPU time per pushed frame.
  fwslam::Preprocessor preprocessor(config, camera, fps);
  fwslam::StageStatistics statistics;
  std::vector<double> totals, cpu;
  auto record = [&](const fwslam::PreprocessedFrame& frame) {
    if (!measured(frame.index)) return;
    statistics.Add(frame.times);
    totals.push_back(frame.times.Total());
  };
  for (int i = 0; i < options.frames; ++i) {
    std::optional<fwslam::PreprocessedFrame> out;
    const double ms = CpuMs([&] { out = preprocessor.Push(i / fps, frames[i]); });
    if (measured(i)) cpu.push_back(ms);
    if (out) record(*out);
  }
  for (const auto& out : preprocessor.Flush()) record(out);

  // 2. Thread CPU time per stage, from the components run alone on the same
  //    frames: the stabilizer without the enhancer, its warp alone, the
  //    enhancer and the colour path alone. flow = stabilizer - remap - fit - fft.
  fwslam::VideoStabilizer stabilizer(config.stabilizer, camera, fps);
  fwslam::VirtualCameraWarper warper(camera, config.stabilizer.warp);
  fwslam::ContrastEnhancer enhancer(config.enhancer);
  const fwslam::ColorBalance balance(config.color_balance);
  std::vector<double> stabilizer_cpu, remap_cpu, enhance_cpu, colour_cpu;
  const fwslam::Mat3 R_real_virtual = fwslam::ExpSO3(fwslam::Vec3(0.02, -0.01, 0.005));
  // The outputs are reused across frames, so the figures are the stages' own
  // work: a fresh 1080p buffer per call costs its page faults (tens of
  // microseconds each on a virtual machine), which glibc may or may not
  // avoid by reusing freed memory; the chain figure shows what they cost.
  cv::Mat warped, mask, grey, enhanced;
  for (int i = 0; i < options.frames; ++i) {
    std::optional<fwslam::StabilizedFrame> out;
    const double push_ms = CpuMs([&] { out = stabilizer.Push(i / fps, stabilizer_frames[i]); });
    if (!measured(i)) continue;
    stabilizer_cpu.push_back(push_ms);
    remap_cpu.push_back(CpuMs([&] { warper.Warp(stabilizer_frames[i], R_real_virtual, &warped, &mask); }));
    enhance_cpu.push_back(CpuMs([&] {
      if (frames[i].channels() == 3) {
        cv::cvtColor(frames[i], grey, cv::COLOR_BGR2GRAY);
      } else {
        grey = frames[i];
      }
      enhancer.EnhanceGrey(grey, &enhanced);
    }));
    if (options.colour) {
      colour_cpu.push_back(CpuMs([&] {
        cv::Mat lab, bgr;
        cv::cvtColor(frames[i], lab, cv::COLOR_BGR2Lab);
        enhancer.EnhanceLab(&lab);
        balance.BalanceLab(&lab);
        cv::cvtColor(lab, bgr, cv::COLOR_Lab2BGR);
      }));
    }
  }
  const double remap = fwslam::Median(remap_cpu);
  const double fit = statistics.Median("fit"), fft = statistics.Median("fft");
  std::map<std::string, double> stage_cpu = {
      {"flow", std::max(0.0, fwslam::Median(stabilizer_cpu) - remap - fit - fft)},
      {"fit", fit},
      {"fft", fft},
      {"remap", remap},
      {"enhance", fwslam::Median(enhance_cpu)},
      {"colour", fwslam::Median(colour_cpu)}};

  std::printf("%dx%d (%s, flow %d px wide, %d frames, %d thread%s): median ms per frame\n", width, height,
              options.colour ? "colour" : options.colour_input ? "colour in, grey out" : "grey", config.stabilizer.flow_width_px, options.frames,
              options.threads, options.threads == 1 ? "" : "s");
  std::printf("  %-8s %7s %7s\n", "stage", "wall", "cpu");
  double cpu_sum = 0.0;
  for (const std::string& stage : statistics.Stages()) {
    const double stage_ms = stage_cpu.count(stage) ? stage_cpu[stage] : 0.0;
    cpu_sum += stage_ms;
    std::printf("  %-8s %7.2f %7.2f\n", stage.c_str(), statistics.Median(stage), stage_ms);
  }
  std::printf("  %-8s %7.2f %7.2f  (sum of the stages; wall mean %.2f)\n", "total", fwslam::Median(totals),
              cpu_sum, std::accumulate(totals.begin(), totals.end(), 0.0) / totals.size());
  std::printf("  %-8s %7s %7.2f  (thread CPU time of the whole chain per pushed frame)\n", "chain", "",
              fwslam::Median(cpu));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = Parse(argc, argv);
    cv::setNumThreads(options.threads);
    if (!options.settings.empty()) {
      const fwslam::Settings settings = fwslam::LoadSettings(options.settings);
      std::printf("%s\n", options.settings.c_str());
      Bench(*settings.camera, settings.preprocess, settings.fps, options);
      return 0;
    }
    for (const cv::Size size : {cv::Size(1920, 1080), cv::Size(640, 480)}) {
      const double f = 0.78 * size.width;
      const fwslam::PinholeRadTanCamera camera({f, f, size.width / 2.0, size.height / 2.0},
                                               {-0.1, 0.03, 0.0, 0.0, 0.0}, size.width, size.height);
      Bench(camera, fwslam::PreprocessorConfig(), kFps, options);
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
