// fw_bench_preprocess [--frames N] [--threads T] [--colour] [--flow-width W]
// Per-stage time per frame of the preprocessing front-end (flow, fit, fft,
// remap, enhance, colour) at 1920x1080 and 640x480 on synthetic jittered
// frames. Prints figures; not a test. One OpenCV thread by default (the
// 10 ms / 1080p target is for one core). Stage times are wall clock (the
// pipeline's StageTimes); the thread CPU time per frame is printed beside
// them because on a shared, loaded machine wall time overstates the cost.

#include <cmath>
#include <ctime>
#include <cstdio>
#include <numeric>
#include <iostream>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/core/timer.h"
#include "fwslam/preprocess/preprocessor.h"

namespace {

double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

struct Options {
  int frames = 120;
  int threads = 1;
  bool colour = false;
  int flow_width = 0;  // 0: the StabilizerConfig default.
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
    } else if (arg == "--colour") {
      options.colour = true;
    } else {
      throw fwslam::Error("fw_bench_preprocess: unknown argument '" + arg +
                          "' (usage: fw_bench_preprocess [--frames N] [--threads T] [--colour] [--flow-width W])");
    }
  }
  if (options.frames < 10) throw fwslam::Error("fw_bench_preprocess: --frames must be >= 10");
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

void Bench(int width, int height, const Options& options) {
  const double f = 0.78 * width;
  fwslam::PinholeRadTanCamera camera({f, f, width / 2.0, height / 2.0}, {-0.1, 0.03, 0.0, 0.0, 0.0},
                                     width, height);
  fwslam::PreprocessorConfig config;
  config.keep_colour = options.colour;
  if (options.flow_width > 0) config.stabilizer.flow_width_px = options.flow_width;
  fwslam::Preprocessor preprocessor(config, camera, 30.0);
  const cv::Mat texture = Texture(cv::Size(width * 5 / 4, height * 5 / 4));
  fwslam::StageStatistics statistics;
  std::vector<double> totals, cpu;
  auto record = [&](const fwslam::PreprocessedFrame& frame) {
    if (frame.index < 5) return;  // Warm-up (allocation, first flow).
    statistics.Add(frame.times);
    totals.push_back(frame.times.Total());
  };
  for (int i = 0; i < options.frames; ++i) {
    const double t = i / 30.0;
    const double dy = 0.05 * height * std::sin(2 * CV_PI * 8.0 * t);
    const cv::Mat A = (cv::Mat_<double>(2, 3) << 1, 0, -width / 8.0 + 2.0 * i, 0, 1, -height / 8.0 + dy);
    cv::Mat frame;
    cv::warpAffine(texture, frame, A, cv::Size(width, height), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    if (!options.colour) cv::cvtColor(frame, frame, cv::COLOR_BGR2GRAY);
    const double cpu_start = ThreadCpuMs();
    auto out = preprocessor.Push(t, frame);
    if (i >= 5) cpu.push_back(ThreadCpuMs() - cpu_start);
    if (out) record(*out);
  }
  for (const auto& out : preprocessor.Flush()) record(out);
  std::printf("%dx%d (%s, flow %d px wide, %d frames, %d thread%s): median ms per frame\n", width, height,
              options.colour ? "colour" : "grey", config.stabilizer.flow_width_px, options.frames,
              options.threads, options.threads == 1 ? "" : "s");
  for (const std::string& stage : statistics.Stages())
    std::printf("  %-8s %7.2f\n", stage.c_str(), statistics.Median(stage));
  std::printf("  %-8s %7.2f  (mean %.2f)\n", "total", fwslam::Median(totals),
              std::accumulate(totals.begin(), totals.end(), 0.0) / totals.size());
  std::printf("  %-8s %7.2f  (thread CPU time per pushed frame, median)\n", "cpu", fwslam::Median(cpu));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = Parse(argc, argv);
    cv::setNumThreads(options.threads);
    Bench(1920, 1080, options);
    Bench(640, 480, options);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
