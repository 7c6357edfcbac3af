#pragma once
// Point clouds as ASCII PLY (the format MeshLab, CloudCompare and Open3D
// read): a header with `element vertex N` and `property double x/y/z`, then
// one `x y z` line per point with 17 significant digits (map points in the
// world frame, metres up to the monocular scale).

#include <string>
#include <vector>

#include "fwslam/core/types.h"

namespace fwslam {

/// Writes `points` to `path`; `comment` (one line, optional) goes into the
/// header. Throws Error("<path>: ...") when the file cannot be written or a
/// point is not finite (PLY readers reject nan/inf).
void WritePointCloudPly(const std::string& path, const std::vector<Vec3>& points,
                        const std::string& comment = "");

}  // namespace fwslam
