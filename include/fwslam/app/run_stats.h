#pragma once
// The record of one SLAM run over a sequence (mono_fw): what System kept for
// every frame (TrackedFrame) plus what only the caller knows (which sequence
// frame each push was, the frames skipped as unreadable, the wall time, an
// interruption), summarized once (RunSummary) and written as stats.json or
// printed as the end-of-run summary.
//
// stats.json (version 1):
//   "settings", "vocabulary", "sequence" (ImageSequence::Describe()),
//   "sequence_path", "options" {stabilizer, enhancer, max_frames, live_camera},
//   "summary" {see RunSummary, same names; plus camera_fps, loop_events
//              [{current_keyframe, loop_keyframe, timestamp, scale, matches,
//              correction_ms}] and mapping_total_ms (per keyframe mapped);
//              the time steps as "timestamps" {median_step_s, gaps,
//              largest_gap_s, frames_out_of_order};
//              "merges" is the count, each merge in "merge_events" [{current,
//              other, merged_map, into_map, timestamp, scale, matches,
//              keyframes_moved, ms}]},
//   "skipped" [{index, reason}],
//   "frames" [{index, timestamp, state, tracked, map, pose_source, relocalized,
//              features, map_matches, flapping_hz, rotation_prior,
//              map_keyframes, map_points, scale_check, times_ms {stage: ms},
//              late_ms (realtime runs), front_end {correction_deg [x,y,z],
//              cutoff_hz, rotation_deg {raw [x,y,z], stabilized [x,y,z]} | null,
//              psnr_db {raw, stabilized} | null (sampled pairs)}}],
//   "front_end" {psnr_every, crop_fraction},
//   "frame_pairs" [{index, raw, front_end}] (files beside stats.json).
// Frame "index" is the frame's position in the sequence (0-based); numbers
// that do not exist are null (no initialization: initialization_frame null).

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fwslam/app/front_end_record.h"
#include "fwslam/core/realtime_pacer.h"
#include "fwslam/slam/system.h"

namespace fwslam {

struct SkippedFrame {
  size_t index = 0;    ///< Position in the sequence.
  std::string reason;  ///< One line naming the file (ImageSequence::Frame::error).
};

/// A raw / front-end frame pair written for the report.
struct FramePairFiles {
  size_t index = 0;       ///< Position in the sequence.
  std::string raw;        ///< File name, relative to the output folder.
  std::string front_end;
};

/// What the caller of System knows about a run.
struct RunInfo {
  std::string settings_path;
  std::string vocabulary_path;
  std::string sequence;       ///< ImageSequence::Describe().
  bool stabilizer = true;     ///< Stabilizer enabled for the run.
  bool enhancer = true;       ///< Enhancer enabled for the run.
  long max_frames = -1;       ///< --max-frames, -1 for all.
  bool live_camera = false;   ///< System.liveCamera (mono_fw --realtime sets it).
  size_t sequence_frames = 0; ///< Frames in the sequence.
  /// Sequence index of every frame given to System, in push order
  /// (TrackedFrame::index counts pushes).
  std::vector<size_t> pushed;
  std::vector<SkippedFrame> skipped;
  double wall_s = 0.0;        ///< From the first frame read to the end of Shutdown, s.
  std::string stopped_by;     ///< "SIGINT" / "SIGTERM" when interrupted, "error" when a frame failed, else empty.
  bool realtime = false;      ///< Frames handed at the camera's pace (mono_fw --realtime).
  double camera_fps = 30.0;   ///< The settings' Camera.fps (the camera buffer's frame period).
  std::vector<double> lateness_ms;  ///< With realtime: how late each pushed frame was handed, ms.
  std::string sequence_path;  ///< As given on the command line.
  /// The front-end's per-frame record (null: none kept).
  const FrontEndRecorder* front_end = nullptr;
  std::vector<FramePairFiles> frame_pairs;
  /// Frames the sequence reader skipped: their timestamp was not after the
  /// previous frame's (ImageSequence::FramesOutOfOrder()).
  size_t frames_out_of_order = 0;
};

/// The time steps of a frame stream as a camera delivered it: a dropped frame
/// leaves a gap, a step of two frame periods or more.
struct FrameSteps {
  double median_step_s = 0.0;  ///< The usual step; 0 with fewer than two frames.
  size_t gaps = 0;             ///< Steps longer than kGapStepFactor times the median.
  double largest_gap_s = 0.0;  ///< The longest of them; 0 without a gap.
  /// A gap is a step this much longer than the median: one dropped frame
  /// doubles the step, while a live camera's timing jitter stays well under
  /// half a period.
  static constexpr double kGapStepFactor = 1.5;
};

/// The steps between consecutive `timestamps` (seconds, increasing).
FrameSteps MeasureFrameSteps(const std::vector<double>& timestamps);

/// The figures of a run, as stats.json's "summary" names them.
struct RunSummary {
  size_t frames = 0;            ///< Frames read: pushed + skipped.
  size_t frames_processed = 0;  ///< Frames that left the front-end and were tracked or tried.
  size_t skipped_frames = 0;    ///< Unreadable frames, reported and skipped.
  size_t tracked_frames = 0;    ///< Frames that had a pose when tracked (any map).
  size_t trajectory_poses = 0;  ///< Poses in CameraTrajectory.txt (the main map's frames).
  double tracked_fraction = 0;  ///< trajectory_poses / frames pushed, in [0, 1].
  long initialization_frame = -1;  ///< Sequence index of the first frame tracked, -1 if none.
  int initializations = 0;      ///< Maps initialized (1 when tracking was never lost).
  size_t maps = 0;              ///< Maps in the Atlas.
  uint64_t main_map = 0;        ///< System::MainMapId(): the map with the most frames.
  size_t odometry_frames = 0;   ///< Frames posed by visual odometry (localization mode, map out of view).
  size_t keyframes = 0;         ///< Keyframes of the main map.
  size_t map_points = 0;        ///< Valid map points of the main map.
  /// Median ms per processed frame of each tracking stage (preprocess,
  /// extract, track) and of their sum ("total").
  std::vector<std::pair<std::string, double>> median_ms;
  /// Median ms per keyframe of each local-mapping stage.
  std::vector<std::pair<std::string, double>> mapping_median_ms;
  /// Keyframes that went through each local-mapping stage (a busy threaded
  /// mapper skips fusion and local BA while another keyframe waits).
  std::vector<std::pair<std::string, double>> mapping_keyframes;
  FrameSteps steps;  ///< The time steps between the frames processed.
  /// Frames skipped because their timestamp was not after the previous
  /// frame's: by the sequence reader (RunInfo) and by System::TrackMonocular.
  size_t frames_out_of_order = 0;
  size_t loops = 0;  ///< Loops closed (corrected).
  /// The scale self-check's collapses (frame_index as a sequence index).
  std::vector<ScaleCollapse> scale_collapses;
  /// Mean ms per keyframe of each loop-closing stage (detect, verify,
  /// correct, total: a mean, since corrections are rare and the median hides them).
  std::vector<std::pair<std::string, double>> loop_mean_ms;
  /// Mean ms per correction of each of its stages (fuse, pose_graph, global_ba, total).
  std::vector<std::pair<std::string, double>> loop_correction_mean_ms;
  /// Maps merged (MapMerging), each merge in order, and the mean ms per merge
  /// of each of its stages (move, fuse, weld_ba, pose_graph, global_ba, total).
  std::vector<MergeRecord> merges;
  std::vector<std::pair<std::string, double>> merge_mean_ms;
  double wall_s = 0.0;
  double fps = 0.0;             ///< Frames pushed / wall_s (the whole run, threads included).
  bool realtime = false;
  LatenessSummary lateness;  ///< Realtime runs: how late the frames were handed; all 0 otherwise.
  bool interrupted = false;
  std::string stopped_by;
};

/// Summarizes a run after System::Shutdown().
RunSummary SummarizeRun(const System& system, const RunInfo& info);

/// Writes stats.json; throws Error("<path>: ...") when it cannot.
void WriteRunStatsJson(const std::string& path, const System& system, const RunInfo& info,
                       const RunSummary& summary);

/// Writes the recorder's frame pairs as JPEGs into `dir`/`subfolder`
/// (NNNNNN_raw.jpg, NNNNNN_front_end.jpg, NNNNNN the sequence index); returns
/// them, or throws Error("<path>: ...") when one cannot be written.
std::vector<FramePairFiles> WriteFramePairs(const std::string& dir, const std::string& subfolder,
                                            const FrontEndRecorder& recorder, const RunInfo& info);

/// The end-of-run summary, a few lines for stdout.
std::string FormatRunSummary(const RunSummary& summary);

/// One warning per scale collapse (a line for stderr each, without newline).
std::vector<std::string> ScaleWarnings(const RunSummary& summary);

}  // namespace fwslam
