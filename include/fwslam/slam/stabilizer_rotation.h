#pragma once
// The stabilizer measures the REAL camera's inter-frame rotation (its flow
// fit); tracking works in the VIRTUAL camera, which the stabilizer rotated by
// R_virtual_real per frame (video_stabilizer.h). This is the conversion.

#include "fwslam/core/types.h"

namespace fwslam {

/// The virtual camera's rotation from the previous frame to the current one:
/// p_vcur = R_vr_cur p_rcur, p_rcur = R_real_cur_prev p_rprev and
/// p_rprev = R_vr_prev^T p_vprev, so R_vcur_vprev = R_vr_cur R_real_cur_prev R_vr_prev^T.
inline Mat3 VirtualInterFrameRotation(const Mat3& R_virtual_real_cur, const Mat3& R_real_cur_prev,
                                      const Mat3& R_virtual_real_prev) {
  return R_virtual_real_cur * R_real_cur_prev * R_virtual_real_prev.transpose();
}

}  // namespace fwslam
