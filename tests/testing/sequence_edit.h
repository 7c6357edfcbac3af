#pragma once
// A rendered sequence as a camera that drops frames or mis-stamps them would
// deliver it (issue #20): a new sequence folder whose frames are chosen
// frames of a source folder (images linked, not copied) with the timestamps
// given, in the given order, beside the source's other files (camera.yaml,
// groundtruth.txt, meta.json, gps.csv), so the usual scoring applies.
// Header-only; tests include it as "../testing/sequence_edit.h".

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "fwslam/core/error.h"
#include "fwslam/io/image_sequence.h"

namespace fwslam::test {

/// One frame of the edited sequence: image `source_index` of the source,
/// stamped `timestamp`.
struct EditedFrame {
  size_t source_index = 0;
  double timestamp = 0.0;
};

/// Writes `destination` (emptied first) from `source` as described above.
inline void WriteEditedSequence(const std::string& source, const std::string& destination,
                                const std::vector<EditedFrame>& frames) {
  namespace fs = std::filesystem;
  const std::unique_ptr<ImageSequence> input = ImageSequence::Open(source, 30.0);
  fs::remove_all(destination);
  fs::create_directories(fs::path(destination) / "images");
  for (const char* name : {"camera.yaml", "groundtruth.txt", "meta.json", "gps.csv"}) {
    const fs::path file = fs::path(source) / name;
    if (fs::exists(file)) fs::copy_file(file, fs::path(destination) / name);
  }
  std::ofstream times(fs::path(destination) / "times.txt");
  for (size_t i = 0; i < frames.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu", i);
    const fs::path image = input->FrameName(frames[i].source_index);
    fs::create_symlink(fs::absolute(image), fs::path(destination) / "images" / (name + image.extension().string()));
    char line[64];
    std::snprintf(line, sizeof(line), "%.17g\n", frames[i].timestamp);
    times << line;
  }
  if (!times.flush()) throw Error(destination + "/times.txt: cannot write");
}

/// The frames of `source` for which keep(i) holds, with their own timestamps.
inline std::vector<EditedFrame> KeptFrames(const std::string& source, const std::function<bool(size_t)>& keep) {
  const std::unique_ptr<ImageSequence> input = ImageSequence::Open(source, 30.0);
  std::vector<EditedFrame> frames;
  for (size_t i = 0; i < input->size(); ++i) {
    if (keep(i)) frames.push_back({i, input->timestamp(i)});
  }
  return frames;
}

}  // namespace fwslam::test
