// The target table and the judge of one input (fuzz_targets.h).

#include "fuzz_targets.h"

#include <cctype>
#include <exception>
#include <filesystem>
#include <fstream>
#include <new>

#include "fwslam/core/error.h"

namespace fwslam::fuzz {
namespace {

namespace fs = std::filesystem;

std::string Identity(const std::string& bytes) { return bytes; }

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out.flush()) throw std::runtime_error(path + ": the fuzz harness cannot write its scratch file");
}

/// Whether `message` is "<file>: <reason>" or "<file>:<line>: <reason>".
bool NamesTheFile(const std::string& message, const std::string& file) {
  if (message.rfind(file + ":", 0) != 0) return false;
  size_t at = file.size() + 1;
  while (at < message.size() && std::isdigit(static_cast<unsigned char>(message[at]))) ++at;
  if (at > file.size() + 1 && (at >= message.size() || message[at++] != ':')) return false;
  return message.size() > at + 1 && message[at] == ' ';
}

/// "" when `message` is one printable line naming the file with a reason, else what is wrong.
std::string CheckErrorMessage(const std::string& message, const std::string& file) {
  if (!NamesTheFile(message, file)) {
    return "the Error does not start with the file's path and a reason: '" + message + "'";
  }
  for (const char c : message) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      return "the Error is not one printable line (control byte " + std::to_string(byte) + "): '" + message + "'";
    }
  }
  return "";
}

}  // namespace

const std::vector<FuzzTarget>& FuzzTargets() {
  static const std::vector<FuzzTarget> targets = {
      {"settings", "LoadSettings + ToSystemSettings of a YAML settings file", "camera.yaml", Identity,
       ParseSettings},
      {"times_txt", "ImageSequence::Open of a sequence folder's times.txt", "seq/times.txt", Identity,
       ParseTimesTxt},
      {"rgb_txt", "ImageSequence::Open of a sequence folder's TUM rgb.txt", "seq_rgb/rgb.txt", Identity,
       ParseRgbTxt},
      {"gps_csv", "ReadGpsCsv of a GPS log", "gps.csv", Identity, ParseGpsCsv},
      {"enu_track", "ReadEnuTrack of a 't east north up' track", "track.txt", Identity, ParseEnuTrack},
      {"tum_trajectory", "ReadTumTrajectory of a TUM trajectory (groundtruth.txt)", "groundtruth.txt", Identity,
       ParseTumTrajectory},
      {"vocabulary", "OrbVocabulary::Load of a vocabulary file, then a transform", "vocabulary.bin", Identity,
       ParseVocabulary},
      {"vocabulary_tree", "the same with the header's sizes and the checksum repaired", "vocabulary.bin",
       RepairVocabulary, ParseVocabulary},
      {"atlas", "ReadAtlasFile + Atlas::LoadMaps of an atlas file", "map.atlas", Identity, ParseAtlas},
      {"atlas_payload", "the same with the bytes as the payload behind a correct header and CRC", "map.atlas",
       WrapAtlasPayload, ParseAtlas},
  };
  return targets;
}

const FuzzTarget& FindFuzzTarget(const std::string& name) {
  std::string names;
  for (const FuzzTarget& target : FuzzTargets()) {
    if (target.name == name) return target;
    names += (names.empty() ? "" : ", ") + target.name;
  }
  throw Error("no fuzz target '" + name + "' (targets: " + names + ")");
}

FuzzOutcome RunFuzzInput(const FuzzTarget& target, const std::string& bytes, const std::string& scratch_folder) {
  const fs::path file = fs::path(scratch_folder) / target.file_name;
  fs::create_directories(file.parent_path());
  WriteBytes(file.string(), target.prepare(bytes));
  FuzzOutcome outcome;
  try {
    outcome.violation = target.parse(scratch_folder, file.string());
    outcome.parsed = true;
  } catch (const Error& e) {
    outcome.error = e.what();
    outcome.violation = CheckErrorMessage(outcome.error, file.string());
  } catch (const std::bad_alloc&) {
    outcome.violation = "std::bad_alloc: an allocation the file's size does not bound";
  } catch (const std::exception& e) {
    outcome.violation = std::string("an exception that is not fwslam::Error: ") + e.what();
  } catch (...) {
    outcome.violation = "an exception that is not a std::exception";
  }
  return outcome;
}

}  // namespace fwslam::fuzz
