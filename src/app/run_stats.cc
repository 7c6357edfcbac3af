#include "fwslam/app/run_stats.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "fwslam/core/error.h"
#include "fwslam/core/realtime_pacer.h"
#include "fwslam/core/timer.h"
#include "fwslam/io/atomic_file.h"
#include "fwslam/io/json_writer.h"

namespace fwslam {
namespace {

constexpr int kStatsVersion = 1;
constexpr double kPercent = 100.0;
constexpr double kDegPerRad = 57.29577951308232;
constexpr int kPairJpegQuality = 85;

void WriteVector(JsonWriter& json, const std::string& key, const Vec3& v) {
  json.Key(key).BeginArray().Value(v.x()).Value(v.y()).Value(v.z()).EndArray();
}

/// Axis-angle of a rotation, degrees.
Vec3 RotationVectorDeg(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return kDegPerRad * aa.angle() * aa.axis();
}

/// The front-end's record of a frame, by push number.
using SamplesByIndex = std::map<int, const FrontEndSample*>;

void WriteFrontEnd(JsonWriter& json, const SamplesByIndex& samples, int index) {
  const auto it = samples.find(index);
  json.Key("front_end");
  if (it == samples.end()) {
    json.Null();
    return;
  }
  const FrontEndSample& s = *it->second;
  json.BeginObject();
  WriteVector(json, "correction_deg", kDegPerRad * s.correction_rad);
  json.Field("cutoff_hz", s.cutoff_hz);
  // The camera's rotation from the previous frame, as measured (raw) and as
  // the virtual camera turns after the correction: R_vr(t) R_cur_prev R_vr(t-1)^T.
  const auto previous = samples.find(index - 1);
  json.Key("rotation_deg");
  if (s.rotation_valid && previous != samples.end()) {
    const Mat3 stabilized = s.R_virtual_real * s.R_cur_prev * previous->second->R_virtual_real.transpose();
    json.BeginObject();
    WriteVector(json, "raw", RotationVectorDeg(s.R_cur_prev));
    WriteVector(json, "stabilized", RotationVectorDeg(stabilized));
    json.EndObject();
  } else {
    json.Null();
  }
  json.Key("psnr_db");
  if (s.psnr_raw_db && s.psnr_stabilized_db) {
    json.BeginObject().Field("raw", *s.psnr_raw_db).Field("stabilized", *s.psnr_stabilized_db).EndObject();
  } else {
    json.Null();
  }
  json.EndObject();
}

/// The timestamp of keyframe `id` in any map, if it is still there.
std::optional<double> KeyFrameTimestamp(const System& system, KeyFrameId id) {
  for (const std::shared_ptr<Map>& map : system.GetAtlas().GetAllMaps()) {
    if (map->HasKeyFrame(id)) return map->GetKeyFrame(id)->Timestamp();
  }
  return std::nullopt;
}

/// "timestamp": keyframe `id`'s, or null when it was erased since.
void WriteKeyFrameTimestamp(JsonWriter& json, const System& system, KeyFrameId id) {
  json.Key("timestamp");
  if (const std::optional<double> t = KeyFrameTimestamp(system, id)) {
    json.Value(*t);
  } else {
    json.Null();
  }
}

/// Sequence index of push number `push`; the push number itself if unknown.
size_t SequenceIndex(const RunInfo& info, int push) {
  const auto i = static_cast<size_t>(push);
  return i < info.pushed.size() ? info.pushed[i] : i;
}

void WritePairs(JsonWriter& json, const std::string& key,
                const std::vector<std::pair<std::string, double>>& pairs) {
  json.Key(key).BeginObject();
  for (const auto& [name, value] : pairs) json.Field(name, value);
  json.EndObject();
}

void WriteSummary(JsonWriter& json, const System& system, const RunInfo& info, const RunSummary& s) {
  json.Key("summary").BeginObject();
  json.Field("frames", s.frames)
      .Field("sequence_frames", info.sequence_frames)
      .Field("frames_processed", s.frames_processed)
      .Field("skipped_frames", s.skipped_frames)
      .Field("tracked_frames", s.tracked_frames)
      .Field("trajectory_poses", s.trajectory_poses)
      .Field("tracked_fraction", s.tracked_fraction);
  json.Key("initialization_frame");
  if (s.initialization_frame >= 0) {
    json.Value(s.initialization_frame);
  } else {
    json.Null();
  }
  json.Field("initializations", s.initializations)
      .Field("maps", s.maps)
      .Field("main_map", s.main_map)
      .Field("odometry_frames", s.odometry_frames)
      .Field("keyframes", s.keyframes)
      .Field("map_points", s.map_points);
  WritePairs(json, "median_ms", s.median_ms);
  WritePairs(json, "mapping_median_ms", s.mapping_median_ms);
  WritePairs(json, "mapping_keyframes", s.mapping_keyframes);
  json.Key("timestamps")
      .BeginObject()
      .Field("median_step_s", s.steps.median_step_s)
      .Field("gaps", s.steps.gaps)
      .Field("largest_gap_s", s.steps.largest_gap_s)
      .Field("frames_out_of_order", s.frames_out_of_order)
      .EndObject();
  json.Field("loops", s.loops);
  // The scale self-check (issue #18): a map whose scale collapses while tracking says OK.
  json.Field("scale_collapses", s.scale_collapses.size());
  json.Key("scale_collapse_events").BeginArray();
  for (const ScaleCollapse& c : s.scale_collapses) {
    json.BeginObject()
        .Field("index", c.frame_index)
        .Field("timestamp", c.check.timestamp)
        .Field("speed_ratio", c.check.speed_ratio)
        .Field("depth_ratio", c.check.depth_ratio)
        .Field("map_dropped", c.map_dropped)
        .EndObject();
  }
  json.EndArray();
  // For the report's timeline and timing plots.
  const SystemSummary system_summary = system.Summary();
  json.Key("loop_events").BeginArray();
  for (const LoopRecord& loop : system_summary.loops) {
    json.BeginObject()
        .Field("current_keyframe", loop.current.value())
        .Field("loop_keyframe", loop.loop.value());
    WriteKeyFrameTimestamp(json, system, loop.current);
    json.Field("scale", loop.scale).Field("matches", loop.matches).Field("correction_ms", loop.correction_ms);
    json.EndObject();
  }
  json.EndArray();
  json.Key("mapping_total_ms").BeginArray();
  for (const double ms : system_summary.mapping.Samples("total")) json.Value(ms);
  json.EndArray();
  json.Field("camera_fps", info.camera_fps);
  WritePairs(json, "loop_mean_ms", s.loop_mean_ms);
  WritePairs(json, "loop_correction_mean_ms", s.loop_correction_mean_ms);
  json.Field("merges", s.merges.size());
  json.Key("merge_events").BeginArray();
  for (const MergeRecord& m : s.merges) {
    json.BeginObject()
        .Field("current", m.current.value())
        .Field("other", m.other.value())
        .Field("merged_map", m.merged.value())
        .Field("into_map", m.into.value());
    WriteKeyFrameTimestamp(json, system, m.current);
    json.Field("scale", m.scale)
        .Field("matches", m.matches)
        .Field("keyframes_moved", m.keyframes_moved)
        .Field("ms", m.ms)
        .EndObject();
  }
  json.EndArray();
  WritePairs(json, "merge_mean_ms", s.merge_mean_ms);
  json.Field("wall_s", s.wall_s).Field("fps", s.fps);
  json.Field("realtime", s.realtime)
      .Field("late_median_ms", s.lateness.median_ms)
      .Field("late_max_ms", s.lateness.max_ms)
      .Field("late_last_ms", s.lateness.last_ms)
      .Field("camera_buffer_frames", s.lateness.camera_buffer_frames);
  json.Field("interrupted", s.interrupted);
  json.Key("stopped_by");
  if (s.interrupted) {
    json.Value(s.stopped_by);
  } else {
    json.Null();
  }
  json.EndObject();
}

void WriteFrame(JsonWriter& json, const RunInfo& info, const SamplesByIndex& samples, const TrackedFrame& frame) {
  json.BeginObject()
      .Field("index", SequenceIndex(info, frame.index))
      .Field("timestamp", frame.timestamp)
      .Field("state", ToString(frame.state))
      .Field("tracked", frame.T_c_w.has_value());
  json.Key("map");
  if (frame.map) {
    json.Value(frame.map->value());
  } else {
    json.Null();
  }
  // Where the pose came from: matched to the map, or visual odometry (localization mode).
  json.Key("pose_source");
  if (frame.T_c_w) {
    json.Value(frame.from_odometry ? "odometry" : "map");
  } else {
    json.Null();
  }
  json.Field("relocalized", frame.relocalized)
      .Field("features", frame.num_features)
      .Field("map_matches", frame.num_map_matches)
      .Field("flapping_hz", frame.flapping_hz)
      .Field("rotation_prior", frame.rotation_prior_used)
      .Field("map_keyframes", frame.map_keyframes)
      .Field("map_points", frame.map_points);
  json.Key("scale_check");
  if (frame.scale_check) {
    json.BeginObject()
        .Field("speed_ratio", frame.scale_check->speed_ratio)
        .Field("depth_ratio", frame.scale_check->depth_ratio)
        .Field("collapse", frame.scale_check->collapse)
        .EndObject();
  } else {
    json.Null();
  }
  json.Key("times_ms").BeginObject();
  for (const auto& [stage, ms] : frame.times.Entries()) json.Field(stage, ms);
  json.EndObject();
  const auto push = static_cast<size_t>(frame.index);
  if (info.realtime && push < info.lateness_ms.size()) json.Field("late_ms", info.lateness_ms[push]);
  WriteFrontEnd(json, samples, frame.index);
  json.EndObject();
}

/// Medians of the stages named in `first` (those recorded), then of the
/// others in recording order, "total" last.
std::vector<std::pair<std::string, double>> OrderedMedians(const StageStatistics& stats,
                                                           std::vector<std::string> first) {
  constexpr const char* kTotal = "total";
  for (const std::string& stage : stats.Stages()) {
    if (stage != kTotal && std::find(first.begin(), first.end(), stage) == first.end()) first.push_back(stage);
  }
  first.push_back(kTotal);
  std::vector<std::pair<std::string, double>> medians;
  for (const std::string& stage : first) {
    if (stats.Count(stage) > 0) medians.emplace_back(stage, stats.Median(stage));
  }
  return medians;
}

}  // namespace

FrameSteps MeasureFrameSteps(const std::vector<double>& timestamps) {
  FrameSteps steps;
  if (timestamps.size() < 2) return steps;
  std::vector<double> step;
  for (size_t i = 1; i < timestamps.size(); ++i) step.push_back(timestamps[i] - timestamps[i - 1]);
  steps.median_step_s = Median(step);
  for (const double dt : step) {
    if (dt > FrameSteps::kGapStepFactor * steps.median_step_s) {
      ++steps.gaps;
      steps.largest_gap_s = std::max(steps.largest_gap_s, dt);
    }
  }
  return steps;
}

RunSummary SummarizeRun(const System& system, const RunInfo& info) {
  RunSummary s;
  const std::vector<TrackedFrame>& frames = system.GetTrackedFrames();
  s.skipped_frames = info.skipped.size();
  s.frames = info.pushed.size() + s.skipped_frames;
  s.frames_processed = frames.size();
  StageStatistics stages;
  std::vector<double> totals;
  for (const TrackedFrame& frame : frames) {
    if (frame.T_c_w) ++s.tracked_frames;
    stages.Add(frame.times);
    totals.push_back(frame.times.Total());
  }
  // Pipeline order (Tracking records "preprocess" last: it is charged to the
  // frame the stabilizer releases).
  s.median_ms = OrderedMedians(stages, {"preprocess", "extract", "track"});
  s.median_ms.emplace_back("total", Median(totals));
  const SystemSummary summary = system.Summary();
  const StageStatistics& mapping_stats = summary.mapping;
  s.mapping_median_ms = OrderedMedians(mapping_stats, {});
  for (const auto& [stage, ms] : s.mapping_median_ms) {
    s.mapping_keyframes.emplace_back(stage, static_cast<double>(mapping_stats.Count(stage)));
  }
  std::vector<double> timestamps;
  for (const TrackedFrame& frame : frames) timestamps.push_back(frame.timestamp);
  s.steps = MeasureFrameSteps(timestamps);
  s.frames_out_of_order = info.frames_out_of_order + summary.frames_out_of_order;
  s.loops = summary.loops.size();
  s.scale_collapses = summary.scale_collapses;
  for (ScaleCollapse& c : s.scale_collapses) c.frame_index = static_cast<int>(SequenceIndex(info, c.frame_index));
  const StageStatistics& loop_stats = summary.loop_closing;
  for (const std::string& stage : loop_stats.Stages()) s.loop_mean_ms.emplace_back(stage, loop_stats.Mean(stage));
  const StageStatistics& correction_stats = summary.loop_corrections;
  for (const std::string& stage : correction_stats.Stages())
    s.loop_correction_mean_ms.emplace_back(stage, correction_stats.Mean(stage));

  s.merges = summary.merges;
  for (const std::string& stage : summary.map_merging.Stages())
    s.merge_mean_ms.emplace_back(stage, summary.map_merging.Mean(stage));

  const MapId main_map = system.MainMapId();
  s.main_map = main_map.value();
  for (const TrackedFrame& frame : system.GetTrackedFrames()) s.odometry_frames += frame.from_odometry ? 1 : 0;
  s.trajectory_poses = system.GetTrajectory(main_map).size();
  s.tracked_fraction = info.pushed.empty() ? 0.0
                                           : static_cast<double>(s.trajectory_poses) /
                                                 static_cast<double>(info.pushed.size());
  const int first = summary.first_tracked_index;
  s.initialization_frame = first < 0 ? -1 : static_cast<long>(SequenceIndex(info, first));
  s.initializations = summary.initializations;
  s.maps = summary.maps;
  s.keyframes = system.GetAtlas().GetMap(main_map)->NumKeyFrames();
  s.map_points = system.Snapshot(main_map).points.size();
  s.wall_s = info.wall_s;
  s.fps = info.wall_s > 0 ? static_cast<double>(info.pushed.size()) / info.wall_s : 0.0;
  s.realtime = info.realtime;
  if (info.realtime) s.lateness = SummarizeLateness(info.lateness_ms, info.camera_fps);
  s.interrupted = !info.stopped_by.empty();
  s.stopped_by = info.stopped_by;
  return s;
}

void WriteRunStatsJson(const std::string& path, const System& system, const RunInfo& info,
                       const RunSummary& summary) {
  std::ostringstream out;
  JsonWriter json(out);
  json.BeginObject()
      .Field("version", kStatsVersion)
      .Field("settings", info.settings_path)
      .Field("vocabulary", info.vocabulary_path)
      .Field("sequence", info.sequence)
      .Field("sequence_path", info.sequence_path);
  json.Key("options")
      .BeginObject()
      .Field("stabilizer", info.stabilizer)
      .Field("enhancer", info.enhancer)
      .Field("max_frames", info.max_frames)
      .Field("live_camera", info.live_camera)
      .EndObject();
  WriteSummary(json, system, info, summary);
  json.Key("skipped").BeginArray();
  for (const SkippedFrame& skipped : info.skipped) {
    json.BeginObject().Field("index", skipped.index).Field("reason", skipped.reason).EndObject();
  }
  json.EndArray();
  SamplesByIndex samples;
  if (info.front_end) {
    for (const FrontEndSample& sample : info.front_end->Samples()) samples[sample.index] = &sample;
  }
  json.Key("frames").BeginArray();
  for (const TrackedFrame& frame : system.GetTrackedFrames()) WriteFrame(json, info, samples, frame);
  json.EndArray();
  json.Key("front_end").BeginObject();
  if (info.front_end) {
    json.Field("psnr_every", info.front_end->GetOptions().psnr_every)
        .Field("crop_fraction", info.front_end->GetOptions().crop_fraction);
  }
  json.EndObject();
  json.Key("frame_pairs").BeginArray();
  for (const FramePairFiles& pair : info.frame_pairs) {
    json.BeginObject().Field("index", pair.index).Field("raw", pair.raw).Field("front_end", pair.front_end).EndObject();
  }
  json.EndArray();
  json.EndObject();
  WriteFileAtomically(path, out.str());
}

std::vector<FramePairFiles> WriteFramePairs(const std::string& dir, const std::string& subfolder,
                                            const FrontEndRecorder& recorder, const RunInfo& info) {
  namespace fs = std::filesystem;
  std::vector<FramePairFiles> files;
  std::error_code error;
  fs::remove_all(fs::path(dir) / subfolder, error);  // An earlier run's pairs.
  const std::vector<FramePair> pairs = recorder.Pairs();
  if (pairs.empty()) return files;
  fs::create_directories(fs::path(dir) / subfolder, error);
  if (error) ThrowInputError((fs::path(dir) / subfolder).string(), "cannot create the folder (" + error.message() + ")");
  for (const FramePair& pair : pairs) {
    FramePairFiles entry;
    entry.index = SequenceIndex(info, pair.index);
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu", entry.index);
    entry.raw = subfolder + "/" + name + "_raw.jpg";
    entry.front_end = subfolder + "/" + name + "_front_end.jpg";
    for (const auto& [file, image] : {std::pair{entry.raw, pair.raw}, std::pair{entry.front_end, pair.front_end}}) {
      const std::string path = (fs::path(dir) / file).string();
      bool ok = false;
      try {
        ok = cv::imwrite(path, image, {cv::IMWRITE_JPEG_QUALITY, kPairJpegQuality});
      } catch (const cv::Exception&) {
        ok = false;
      }
      if (!ok) ThrowInputError(path, "cannot write the frame");
    }
    files.push_back(entry);
  }
  return files;
}

std::vector<std::string> ScaleWarnings(const RunSummary& s) {
  std::vector<std::string> warnings;
  char line[320];
  for (const ScaleCollapse& c : s.scale_collapses) {
    std::snprintf(line, sizeof(line),
                  "scale collapse at frame %d (%.2f s): keyframe speed x%.2f and scene depth x%.2f in map units "
                  "over the last window while tracking said OK; %s",
                  c.frame_index, c.check.timestamp, c.check.speed_ratio, c.check.depth_ratio,
                  c.map_dropped ? "the young map was dropped and initialization starts again"
                                : "the trajectory's scale is not trustworthy from here");
    warnings.emplace_back(line);
  }
  return warnings;
}

namespace {

/// " stage value" for each stage, the value with `decimals` decimals.
void AppendStages(std::ostringstream& text, const std::vector<std::pair<std::string, double>>& stages,
                  int decimals) {
  char value[64];
  for (const auto& [stage, number] : stages) {
    std::snprintf(value, sizeof(value), "%.*f", decimals, number);
    text << ' ' << stage << ' ' << value;
  }
}

}  // namespace

std::string FormatRunSummary(const RunSummary& s) {
  std::ostringstream text;
  char line[256];
  std::snprintf(line, sizeof(line), "frames      %zu read, %zu skipped, %zu tracked (%.1f %%)%s\n", s.frames,
                s.skipped_frames, s.trajectory_poses, kPercent * s.tracked_fraction,
                s.interrupted ? (", interrupted by " + s.stopped_by).c_str() : "");
  text << line;
  if (s.initialization_frame >= 0) {
    std::snprintf(line, sizeof(line), "initialized at frame %ld (%d initialization%s, %zu map%s)\n",
                  s.initialization_frame, s.initializations, s.initializations == 1 ? "" : "s", s.maps,
                  s.maps == 1 ? "" : "s");
  } else {
    std::snprintf(line, sizeof(line), "never initialized\n");
  }
  text << line;
  text << "map         " << s.keyframes << " keyframes, " << s.map_points << " map points\n";
  if (s.steps.gaps > 0 || s.frames_out_of_order > 0) {
    std::snprintf(line, sizeof(line),
                  "timestamps  %zu gap%s (largest %.3f s, median step %.3f s), %zu frame%s out of order skipped\n",
                  s.steps.gaps, s.steps.gaps == 1 ? "" : "s", s.steps.largest_gap_s, s.steps.median_step_s,
                  s.frames_out_of_order, s.frames_out_of_order == 1 ? "" : "s");
    text << line;
  }
  text << "median ms   per frame:";
  AppendStages(text, s.median_ms, 1);
  text << '\n';
  if (!s.mapping_median_ms.empty()) {
    text << "median ms   local mapping per keyframe:";
    AppendStages(text, s.mapping_median_ms, 1);
    text << '\n';
    text << "keyframes   through each local-mapping stage:";
    AppendStages(text, s.mapping_keyframes, 0);
    text << '\n';
  }
  if (!s.loop_mean_ms.empty()) {
    text << "loops       " << s.loops << " closed; mean ms per keyframe:";
    AppendStages(text, s.loop_mean_ms, 1);
    if (!s.loop_correction_mean_ms.empty()) text << "; per correction:";
    AppendStages(text, s.loop_correction_mean_ms, 1);
    text << '\n';
  }
  if (!s.merges.empty()) {
    text << "merges      " << s.merges.size() << " (";
    for (size_t m = 0; m < s.merges.size(); ++m) {
      std::snprintf(line, sizeof(line), "%smap %llu into map %llu", m > 0 ? ", " : "",
                    static_cast<unsigned long long>(s.merges[m].merged.value()),
                    static_cast<unsigned long long>(s.merges[m].into.value()));
      text << line;
    }
    text << "); mean ms per merge:";
    AppendStages(text, s.merge_mean_ms, 1);
    text << '\n';
  }
  std::snprintf(line, sizeof(line), "speed       %.1f FPS (%.1f s wall)\n", s.fps, s.wall_s);
  text << line;
  if (s.realtime) {
    std::snprintf(line, sizeof(line),
                  "realtime    frames taken late by median %.1f ms, max %.1f ms (a camera buffer of %d frames "
                  "drops none), last %.1f ms\n",
                  s.lateness.median_ms, s.lateness.max_ms, s.lateness.camera_buffer_frames, s.lateness.last_ms);
    text << line;
  }
  return text.str();
}

}  // namespace fwslam
