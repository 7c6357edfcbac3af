#include "fwslam/slam/atlas_file.h"

#include <zlib.h>

#include "fwslam/geometry/camera_model.h"
#include "fwslam/io/binary_archive.h"
#include "fwslam/place_recognition/orb_vocabulary.h"
#include "fwslam/slam/map_data_codec.h"

namespace fwslam {
namespace {

constexpr FileMagic kAtlasMagic = {'F', 'W', 'A', 'T', 'L', 'A', 'S', '\0'};

}  // namespace

void WriteAtlasFile(const std::string& path, const AtlasFileContents& contents) {
  BinaryWriter out;
  out.Put<uint64_t>(contents.fingerprints.vocabulary);
  out.Put<uint64_t>(contents.fingerprints.camera);
  out.Put<uint64_t>(contents.next_ids.keyframe);
  out.Put<uint64_t>(contents.next_ids.map_point);
  out.Put<uint64_t>(contents.next_ids.map);
  out.Put<uint8_t>(contents.active_map ? 1 : 0);
  out.Put<uint64_t>(contents.active_map ? contents.active_map->value() : 0);
  out.Put<uint64_t>(contents.maps.size());
  for (const MapData& map : contents.maps) EncodeMapData(map, &out);
  out.WriteFile(path, kAtlasMagic, kAtlasFileVersion);
}

AtlasFileContents ReadAtlasFile(const std::string& path) {
  BinaryReader in(path, kAtlasMagic, kAtlasFileVersion, "an atlas file");
  AtlasFileContents contents;
  contents.fingerprints.vocabulary = in.Get<uint64_t>();
  contents.fingerprints.camera = in.Get<uint64_t>();
  contents.next_ids.keyframe = in.Get<uint64_t>();
  contents.next_ids.map_point = in.Get<uint64_t>();
  contents.next_ids.map = in.Get<uint64_t>();
  const uint8_t has_active = in.Get<uint8_t>();
  const MapId active(in.Get<uint64_t>());
  if (has_active > 1) in.Fail("bad active-map flag");
  if (has_active == 1) contents.active_map = active;
  // A map needs at least its id, root flag and seven list counts.
  const size_t maps = in.GetCount(sizeof(uint64_t) * 8 + 1);
  contents.maps.reserve(maps);
  bool active_found = !contents.active_map;
  for (size_t i = 0; i < maps; ++i) {
    contents.maps.push_back(DecodeMapData(&in));
    if (i > 0 && !(contents.maps[i - 1].id < contents.maps[i].id)) in.Fail("maps not in increasing id order");
    active_found = active_found || contents.maps.back().id == *contents.active_map;
  }
  if (!active_found) in.Fail("the active map " + std::to_string(active.value()) + " is not in the file");
  in.ExpectEnd();
  return contents;
}

uint64_t VocabularyFingerprint(const OrbVocabulary& vocabulary) { return vocabulary.Vocabulary().Fingerprint(); }

uint64_t CameraFingerprint(const CameraModel& camera) {
  // The exact pinhole numbers; the lens beyond it as DescribeLens() names it.
  const PinholeIntrinsics& K = camera.Intrinsics();
  const double numbers[] = {K.fx, K.fy, K.cx, K.cy, static_cast<double>(camera.width),
                            static_cast<double>(camera.height)};
  const std::string lens = camera.Name() + " " + camera.DescribeLens();
  uLong crc = crc32_z(0L, Z_NULL, 0);
  crc = crc32_z(crc, reinterpret_cast<const Bytef*>(numbers), sizeof(numbers));
  crc = crc32_z(crc, reinterpret_cast<const Bytef*>(lens.data()), lens.size());
  return crc;
}

}  // namespace fwslam
