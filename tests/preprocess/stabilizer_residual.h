#pragma once
// How much of a fw_synth flight's true rotation jitter the stabilizer leaves:
// the RMS angle of the real camera (before) and of the virtual camera (after)
// to the jitter-free path (groundtruth_smooth.txt). Shared by the rendered
// sequence tests and the measure_stabilizer tool.

#include <vector>

#include "fwslam/preprocess/video_stabilizer.h"
#include "rendered_sequence.h"

namespace fwslam {
namespace testing {

struct StabilizedRun {
  std::vector<StabilizedFrame> frames;  ///< In frame order, one per image.
};

/// Runs a VideoStabilizer with `config` over every image (grey) of the sequence.
StabilizedRun RunStabilizer(const RenderedSequence& seq, const StabilizerConfig& config);

struct JitterResidual {
  double before_deg = 0.0;  ///< RMS angle real camera -> jitter-free path.
  double after_deg = 0.0;   ///< RMS angle virtual camera -> jitter-free path.
  double Fraction() const { return before_deg > 0 ? after_deg / before_deg : 0.0; }
};

/// Over the given frames (indices into the sequence); frames before
/// `from_s` seconds are left out.
JitterResidual MeasureResidual(const RenderedSequence& seq, const std::vector<StabilizedFrame>& frames,
                               double from_s = 0.0);

}  // namespace testing
}  // namespace fwslam
