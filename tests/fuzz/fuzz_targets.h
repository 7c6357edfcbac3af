#pragma once
// The fuzz targets: every parser of outside data, each behind one entry that
// takes any bytes, writes them as the file the parser reads and parses it the
// way the product does. Shared by the libFuzzer executables (fuzz_<name>,
// built with -DFWSLAM_FUZZ=ON and clang, libfuzzer_main.cc) and the corpus
// replay test (test_fuzz_corpus, any compiler), so both judge an input alike.
//
// The contract every parser keeps (issue #20): any byte string gives either a
// value that holds the parser's documented invariants, or one fwslam::Error
// whose message starts with the file's path, then ": " and a reason, on one
// printable line. Never an abort, an exception of another type, an allocation
// sized by a count read from the file beyond the file's size, or a read past
// the end (the sanitizers and libFuzzer's -malloc_limit_mb catch those).

#include <string>
#include <vector>

namespace fwslam::fuzz {

/// What one input gave.
struct FuzzOutcome {
  bool parsed = false;    ///< The parser returned a value (its invariants checked).
  std::string error;      ///< The fwslam::Error's message when it threw one.
  std::string violation;  ///< Empty when the contract held, else what broke it.
};

struct FuzzTarget {
  /// Also the corpus folder's name (tests/fuzz/corpus/<name>) and fuzz_<name>.
  std::string name;
  /// The parser and what the bytes are, one line.
  std::string description;
  /// Name of the file the bytes are written to, inside the scratch folder.
  std::string file_name;
  /// The file's bytes from the fuzzer's: the identity for most targets; the
  /// binary formats' *_payload / *_tree targets repair checksums and sizes
  /// there so that mutations reach the decoder behind them.
  std::string (*prepare)(const std::string& bytes);
  /// Parses `file` (inside `folder`) as the product does and checks the
  /// value's invariants: returns "" when they hold, else what is wrong. Lets
  /// the parser's exceptions through.
  std::string (*parse)(const std::string& folder, const std::string& file);
};

/// Every target, in a fixed order.
const std::vector<FuzzTarget>& FuzzTargets();
/// The target named `name`; throws fwslam::Error listing the names otherwise.
const FuzzTarget& FindFuzzTarget(const std::string& name);

/// Runs one input through `target` in `scratch_folder` (created if missing;
/// the target's files inside are overwritten) and judges the outcome.
FuzzOutcome RunFuzzInput(const FuzzTarget& target, const std::string& bytes, const std::string& scratch_folder);

/// The targets' parse functions (text_targets.cc, binary_targets.cc).
std::string ParseSettings(const std::string& folder, const std::string& file);
std::string ParseTimesTxt(const std::string& folder, const std::string& file);
std::string ParseRgbTxt(const std::string& folder, const std::string& file);
std::string ParseGpsCsv(const std::string& folder, const std::string& file);
std::string ParseEnuTrack(const std::string& folder, const std::string& file);
std::string ParseTumTrajectory(const std::string& folder, const std::string& file);
std::string ParseVocabulary(const std::string& folder, const std::string& file);
std::string ParseAtlas(const std::string& folder, const std::string& file);
/// bow's layout with the header's counts and payload size made to agree with
/// the bytes there are and the FNV-1a checksum recomputed.
std::string RepairVocabulary(const std::string& bytes);
/// The bytes as the payload of an atlas file with a correct header and CRC-32.
std::string WrapAtlasPayload(const std::string& bytes);

/// Images in the sequence folders of times_txt (ImageSequence::Open needs as
/// many timestamps as images; it does not decode them).
inline constexpr int kSequenceImages = 8;

}  // namespace fwslam::fuzz
