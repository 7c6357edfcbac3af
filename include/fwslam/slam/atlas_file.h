#pragma once
// The atlas file (mono_fw --save-map / --load-map, System.SaveAtlasToFile /
// System.LoadAtlasFromFile): every map of an Atlas as plain data (MapData),
// the id counters, the active map, and the fingerprints of what the maps were
// made with, in a binary container of our own (io/binary_archive.h: magic
// "FWATLAS", a format version, a CRC-32 of the payload).
//
// Payload, version 1 (little-endian; a count precedes every list):
//   vocabulary fingerprint u64, camera fingerprint u64
//   next ids: keyframe u64, map point u64, map u64
//   has active map u8, active map id u64
//   maps: count, then each MapData (map_data_codec.cc: keyframes with their
//   features, poses, scales and real-from-virtual rotations; points; the
//   observation, covisibility, spanning-tree and loop edges; erasure records)
// The keyframes' bag-of-words is not stored: recomputing it from the stored
// descriptors at load is cheaper than reading it (docs/benchmarks.md).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fwslam/map/ids.h"
#include "fwslam/map/map_data.h"

namespace fwslam {

class CameraModel;
class OrbVocabulary;

/// What the maps depend on: a map is only usable with the same vocabulary
/// (its keyframes' words) and the same camera (its keypoints' geometry).
struct AtlasFingerprints {
  uint64_t vocabulary = 0;  ///< VocabularyFingerprint(); 0 without a vocabulary.
  uint64_t camera = 0;      ///< CameraFingerprint().
  bool operator==(const AtlasFingerprints& other) const {
    return vocabulary == other.vocabulary && camera == other.camera;
  }
};

struct AtlasFileContents {
  AtlasFingerprints fingerprints;
  NextIds next_ids;
  std::optional<MapId> active_map;
  std::vector<MapData> maps;  ///< By increasing id.
};

inline constexpr uint32_t kAtlasFileVersion = 1;

/// Writes `contents` to `path` atomically (a temporary file renamed over it).
/// Throws Error("<path>: <problem>").
void WriteAtlasFile(const std::string& path, const AtlasFileContents& contents);
/// Reads an atlas file. Throws Error("<path>: <problem>") for a missing,
/// truncated or corrupt file, another format version, or values that are not
/// a consistent map (each map is also checked by MapBuilder when restored).
AtlasFileContents ReadAtlasFile(const std::string& path);

/// The vocabulary's content (tree, centres, weights), not its file name.
uint64_t VocabularyFingerprint(const OrbVocabulary& vocabulary);
/// The lens model's name, image size and parameters.
uint64_t CameraFingerprint(const CameraModel& camera);

}  // namespace fwslam
