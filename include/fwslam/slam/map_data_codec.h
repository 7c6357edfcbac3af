#pragma once
// One Map's plain data (map/map_data.h) to and from the bytes of a binary
// container (io/binary_archive.h): the part of the atlas file (atlas_file.h)
// that holds one map. Every field of MapData is written, so decoding what was
// encoded gives an equal MapData. The decoder bounds every count by the bytes
// left and rejects values no map can hold (a non-finite pose, a keypoint
// count that disagrees with the descriptors); the graph's consistency is
// checked by MapBuilder::Build when the map is restored.

#include "fwslam/io/binary_archive.h"
#include "fwslam/map/map_data.h"

namespace fwslam {

void EncodeMapData(const MapData& map, BinaryWriter* out);
/// Throws Error("<file>: map <id>: <problem>").
MapData DecodeMapData(BinaryReader* in);

}  // namespace fwslam
