#pragma once
// Writes a complete synthetic sequence folder:
//   images/NNNNNN.png   distorted BGR frames
//   times.txt           one timestamp (s) per frame
//   rgb.txt             TUM list `timestamp images/NNNNNN.png`
//   groundtruth.txt     TUM T_w_c of the TRUE camera pose (jitter included)
//   groundtruth_smooth.txt  TUM T_w_c of the jitter-free base path
//   jitter.csv          per-frame flapping / vibration rotation and jitter translation
//   gps.csv             timestamp,latitude,longitude,altitude (noisy, LocalCartesian Reverse)
//   camera.yaml         ORB-SLAM3 settings (old key style) of the camera
//   meta.json           all parameters, path length, duration, true flapping frequency

#include <string>

#include "fwslam/synth/synth_options.h"
#include "fwslam/synth/synth_renderer.h"

namespace fwslam {

struct SequenceSummary {
  int num_frames = 0;
  double render_seconds = 0;      ///< Wall time of the whole call, s.
  double scene_seconds = 0;       ///< Building scene, textures and maps, s.
  double frame_ms = 0;            ///< Mean rendering time per frame, ms.
  double write_ms = 0;            ///< Mean PNG writing time per frame, ms.
  double path_length_m = 0;
  double mean_flap_hz = 0;        ///< Mean of the per-frame true flapping frequency (0 without jitter).
  double mean_subexposures = 0;   ///< Renders averaged per frame.
};

/// Renders and writes everything into out_dir (created if needed). Throws
/// Error on bad options or when a file cannot be written.
SequenceSummary RenderSequence(const SynthOptions& options, const std::string& out_dir);

/// The individual writers (RenderSequence calls them; tests may too).
void WriteCameraYaml(const SynthOptions& options, const PinholeRadTanCamera& camera, const std::string& path);
void WriteJitterCsv(const SynthRenderer& renderer, const std::string& path);
void WriteGpsCsv(const SynthRenderer& renderer, const std::string& path);

}  // namespace fwslam
