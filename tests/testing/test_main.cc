// The GoogleTest entry point of every test executable (fwslam_add_gtest).
//
// FWSLAM_TEST_OPENCV_THREADS, when set, is passed to cv::setNumThreads before
// any test runs. scripts/run_sanitizers.sh sets it to 0 for ThreadSanitizer:
// OpenCV's parallel loops then run serially on the calling thread. Debian's
// OpenCV hands parallel_for_ bodies to oneTBB, which is not instrumented, so
// TSan cannot see those hand-offs and reports them as races; serial loops keep
// every report about threads our own code starts.

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <opencv2/core/utility.hpp>

namespace {

constexpr const char* kOpenCvThreadsVariable = "FWSLAM_TEST_OPENCV_THREADS";

/// Applies the variable; false (with a one-line message) when it is not an integer >= 0.
bool ApplyOpenCvThreads() {
  const char* value = std::getenv(kOpenCvThreadsVariable);
  if (value == nullptr || *value == '\0') return true;
  char* end = nullptr;
  errno = 0;
  const long threads = std::strtol(value, &end, 10);
  if (errno != 0 || *end != '\0' || threads < 0 || threads > 1024) {
    std::fprintf(stderr, "%s: '%s' is not a thread count (an integer 0..1024; 0 = serial)\n",
                 kOpenCvThreadsVariable, value);
    return false;
  }
  cv::setNumThreads(static_cast<int>(threads));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (!ApplyOpenCvThreads()) return 2;
  return RUN_ALL_TESTS();
}
