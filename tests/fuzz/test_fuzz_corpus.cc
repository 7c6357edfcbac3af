// Replays every fuzz target's committed corpus (tests/fuzz/corpus/<target>/)
// through the same entry the libFuzzer executables use (fuzz_targets.h), with
// any compiler: each file must keep the contract (a value, or one
// fwslam::Error naming the file with a reason). Files named valid_* must give
// a value (they are the seeds that reach deep into the parser); regression_*
// files are inputs a fuzzing run once broke the contract with (a crash, an
// oversized allocation, a foreign exception, a value that broke an
// invariant), each malformed, so each must now be rejected with an Error: a
// build whose parser accepts one again fails here even without the
// sanitizers or libFuzzer's allocation limit. Each target's corpus holds
// valid files and near-misses.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "fuzz_targets.h"

namespace fwslam::fuzz {
namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool StartsWith(const std::string& text, const std::string& prefix) { return text.rfind(prefix, 0) == 0; }

class FuzzCorpus : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzCorpus, EveryFileKeepsTheContract) {
  const FuzzTarget& target = FindFuzzTarget(GetParam());
  const fs::path corpus = fs::path(FWSLAM_SOURCE_DIR) / "tests/fuzz/corpus" / target.name;
  ASSERT_TRUE(fs::is_directory(corpus)) << corpus;
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(corpus)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  const std::string scratch = std::string(FWSLAM_TEST_DATA_DIR) + "/fuzz_corpus/" + target.name;
  fs::remove_all(scratch);
  int valid = 0, errors = 0;
  for (const fs::path& file : files) {
    const std::string name = file.filename().string();
    const FuzzOutcome outcome = RunFuzzInput(target, ReadBytes(file), scratch);
    EXPECT_EQ(outcome.violation, "") << name;
    if (StartsWith(name, "valid")) {
      EXPECT_TRUE(outcome.parsed) << name << ": " << outcome.error;
    }
    if (StartsWith(name, "regression")) {
      EXPECT_FALSE(outcome.parsed) << name << " is accepted again";
    }
    valid += outcome.parsed ? 1 : 0;
    errors += outcome.parsed ? 0 : 1;
  }
  std::printf("%s: %zu corpus files, %d parsed, %d rejected with an Error naming the file\n", target.name.c_str(),
              files.size(), valid, errors);
  EXPECT_GE(valid, 1) << "the corpus has no valid file";
  EXPECT_GE(errors, 1) << "the corpus has no near-miss";
}

std::vector<std::string> TargetNames() {
  std::vector<std::string> names;
  for (const FuzzTarget& target : FuzzTargets()) names.push_back(target.name);
  return names;
}

// tests/fuzz/CMakeLists.txt builds one fuzz_<name> per name of its list.
TEST(FuzzTargets, TheBuildListsEveryTarget) {
  std::string names;
  for (const std::string& name : TargetNames()) names += (names.empty() ? "" : ",") + name;
  EXPECT_EQ(names, FWSLAM_FUZZ_TARGET_LIST);
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzCorpus, ::testing::ValuesIn(TargetNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace fwslam::fuzz
