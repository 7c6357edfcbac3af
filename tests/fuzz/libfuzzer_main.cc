// One libFuzzer executable per target (fuzz_<name>, built with
// -DFWSLAM_FUZZ=ON): FWSLAM_FUZZ_TARGET names the target at compile time.
// An input that breaks the contract (fuzz_targets.h) prints what broke and
// aborts, which libFuzzer records as a crash with the input saved.
//
// Scratch files go to $FWSLAM_FUZZ_SCRATCH, else a folder of this process
// under /dev/shm (memory: a file per input costs microseconds) or the temp
// folder; it is removed at exit.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "fuzz_targets.h"

namespace {

namespace fs = std::filesystem;

struct Scratch {
  std::string folder;
  ~Scratch() {
    std::error_code ignored;
    if (!folder.empty()) fs::remove_all(folder, ignored);
  }
};

Scratch& TheScratch() {
  static Scratch scratch;
  return scratch;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* configured = std::getenv("FWSLAM_FUZZ_SCRATCH");
  const fs::path base = configured ? fs::path(configured)
                        : fs::is_directory("/dev/shm") ? fs::path("/dev/shm")
                                                       : fs::temp_directory_path();
  TheScratch().folder =
      (base / ("fwslam_fuzz_" + std::string(FWSLAM_FUZZ_TARGET) + "_" + std::to_string(getpid()))).string();
  fwslam::fuzz::FindFuzzTarget(FWSLAM_FUZZ_TARGET);  // Fails at start-up for an unknown name.
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fwslam::fuzz::FuzzTarget& target = fwslam::fuzz::FindFuzzTarget(FWSLAM_FUZZ_TARGET);
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const fwslam::fuzz::FuzzOutcome outcome = fwslam::fuzz::RunFuzzInput(target, bytes, TheScratch().folder);
  if (!outcome.violation.empty()) {
    std::fprintf(stderr, "fuzz_%s: contract broken: %s\n", FWSLAM_FUZZ_TARGET, outcome.violation.c_str());
    std::abort();
  }
  return 0;
}
