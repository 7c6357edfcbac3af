// fw_bench_features: ORB extraction time on a procedural textured image.
//
//   fw_bench_features [--repetitions N] [--threads T] [--image PATH]
//
// Prints, for 1920x1080 with 2000 features and 640x480 with 1000, each without
// a mask and with a stabilizer-like one (the image rolled 3 degrees), the median
// and the 90th percentile of the wall-clock extraction time over N repetitions
// (after one warm-up call), the median process CPU time (all threads; less
// sensitive to other load on a shared machine) and the keypoint count.
// --threads sets OpenCV's thread count (0 = OpenCV's default). --image
// replaces the procedural texture by an image file (read as grey, resized to
// each case's size).

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/core/timer.h"
#include "fwslam/features/orb_extractor.h"
#include "procedural_image.h"

namespace {

// CPU time of the whole process (every thread), milliseconds.
double ProcessCpuMs() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return now.tv_sec * 1e3 + now.tv_nsec * 1e-6;
}

struct Case {
  cv::Size size;
  int features;
  bool masked;  ///< With a valid mask like the stabilizer's: the image rotated by kMaskRollDeg.
};

/// Roll of the virtual camera behind the benchmark's mask, degrees: a typical
/// stabilizer correction, which leaves invalid wedges along every border.
constexpr double kMaskRollDeg = 3.0;

cv::Mat RolledValidMask(const cv::Size& size) {
  const cv::Mat rotation =
      cv::getRotationMatrix2D(cv::Point2f(0.5f * size.width, 0.5f * size.height), kMaskRollDeg, 1.0);
  cv::Mat mask;
  cv::warpAffine(cv::Mat(size, CV_8UC1, cv::Scalar(255)), mask, rotation, size, cv::INTER_NEAREST,
                 cv::BORDER_CONSTANT, cv::Scalar(0));
  return mask;
}

void RunCase(const Case& c, int repetitions, const cv::Mat& source) {
  cv::Mat image;
  if (source.empty()) {
    image = fwslam::testing::ProceduralTexture(c.size, 1);
  } else {
    cv::resize(source, image, c.size, 0, 0, cv::INTER_AREA);
  }
  const cv::Mat mask = c.masked ? RolledValidMask(c.size) : cv::Mat();
  fwslam::ORBextractorConfig config;
  config.num_features = c.features;
  fwslam::ORBextractor extractor(config);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  extractor.Extract(image, mask, &keypoints, &descriptors);  // Warm-up.
  std::vector<double> times, cpu_times;
  for (int r = 0; r < repetitions; ++r) {
    const double cpu_start = ProcessCpuMs();
    fwslam::Timer timer;
    extractor.Extract(image, mask, &keypoints, &descriptors);
    times.push_back(timer.ElapsedMs());
    cpu_times.push_back(ProcessCpuMs() - cpu_start);
  }
  std::sort(times.begin(), times.end());
  const double p90 = times[static_cast<size_t>(0.9 * (times.size() - 1))];
  std::printf("%dx%d  nFeatures=%d %s keypoints=%zu  median=%.2f ms  p90=%.2f ms  cpu=%.2f ms  (%d reps, %d threads)\n",
              c.size.width, c.size.height, c.features, c.masked ? "masked  " : "no mask ", keypoints.size(), fwslam::Median(times), p90,
              fwslam::Median(cpu_times), repetitions, cv::getNumThreads());
}

int ParsePositive(const std::string& flag, const char* value) {
  char* end = nullptr;
  const long parsed = std::strtol(value, &end, 10);
  if (end == value || *end != '\0' || parsed < 0) throw fwslam::Error(flag + ": expected a non-negative integer");
  return static_cast<int>(parsed);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    int repetitions = 50;
    int threads = 0;
    std::string image_path;
    for (int i = 1; i < argc; ++i) {
      const std::string flag = argv[i];
      if (i + 1 >= argc) throw fwslam::Error(flag + ": missing value");
      if (flag == "--repetitions") {
        repetitions = std::max(1, ParsePositive(flag, argv[++i]));
      } else if (flag == "--threads") {
        threads = ParsePositive(flag, argv[++i]);
      } else if (flag == "--image") {
        image_path = argv[++i];
      } else {
        throw fwslam::Error("unknown option " + flag);
      }
    }
    if (threads > 0) cv::setNumThreads(threads);
    cv::Mat source;
    if (!image_path.empty()) {
      source = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
      if (source.empty()) throw fwslam::Error(image_path + ": cannot read the image");
    }
    RunCase({{1920, 1080}, 2000, false}, repetitions, source);
    RunCase({{1920, 1080}, 2000, true}, repetitions, source);
    RunCase({{640, 480}, 1000, false}, repetitions, source);
    RunCase({{640, 480}, 1000, true}, repetitions, source);
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "fw_bench_features: %s\n", error.what());
    return 1;
  }
}
