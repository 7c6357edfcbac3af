#pragma once
// The project's one TUM trajectory reader/writer. A TUM file holds one pose
// per line, `t tx ty tz qx qy qz qw`: the timestamp in seconds and the pose
// T_w_c (camera-to-world; see core/types.h), translation in metres and the
// rotation as a unit quaternion (Hamilton, scalar last). Lines starting with
// '#' and blank lines are comments.

#include <string>
#include <vector>

#include "fwslam/core/types.h"

namespace fwslam {

struct StampedPose {
  double timestamp = 0.0;        ///< Seconds.
  SE3 T_w_c = SE3::Identity();   ///< Camera-to-world.
};

/// Reads a TUM trajectory. Throws Error("<path>:<line>: ...") on a malformed
/// line (wrong field count, non-numeric field, zero-norm quaternion) and
/// Error("<path>: ...") when the file cannot be opened. Quaternions are
/// normalized; timestamps are kept in file order.
std::vector<StampedPose> ReadTumTrajectory(const std::string& path);

/// Writes a TUM trajectory with full double precision (17 significant
/// digits, `t tx ty tz qx qy qz qw` separated by single spaces), an optional
/// '#' comment line first: fw_synth's ground truth and System's
/// CameraTrajectory.txt / KeyFrameTrajectory.txt. Written atomically
/// (io/atomic_file.h); throws Error("<path>: cannot open for writing (...)")
/// or Error("<path>: write failed (...)").
void WriteTumTrajectory(const std::string& path, const std::vector<StampedPose>& poses,
                        const std::string& comment = "");

}  // namespace fwslam
