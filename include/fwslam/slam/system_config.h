#pragma once
// Options of the SLAM system as a whole, read from our own "System.*" keys
// and ORB-SLAM3's System.LoadAtlasFromFile / SaveAtlasToFile. The SLAM
// engineers extend this struct; config/settings.cc reads it.

#include <limits>
#include <string>

#include "fwslam/core/option_problems.h"

namespace fwslam {

struct SystemConfig {
  /// System.deterministic: run tracking and local mapping in one thread, one
  /// step per frame (ProcessOne), so a run is repeatable bit for bit. Off: the
  /// threaded ORB-SLAM3 architecture, faster but timing-dependent.
  bool deterministic = false;
  /// System.seed: seed of every random choice (RANSAC, sampling) so that a
  /// deterministic run is reproducible; >= 0.
  int seed = 0;
  /// System.useStabilizerRotationPrior: give tracking the inter-frame camera
  /// rotation estimated by the stabilizer as the motion prior, instead of the
  /// constant-velocity model alone (flapping makes the latter wrong every
  /// half wing beat).
  bool use_stabilizer_rotation_prior = true;
  /// System.pipelinePreprocessing: run the preprocessing front-end in a thread
  /// of its own, one frame ahead of tracking (same frames, one frame more of
  /// delay), so it leaves the tracking thread's critical path. On by default,
  /// with pipelineExtraction: at a live camera's pace (mono_fw --realtime) the
  /// ORB-SLAM3 bar circles at 1280x720 then keep 30 FPS (at most 20-290 ms
  /// late) where the whole frame in one thread falls 0.8-1.2 s behind; offline
  /// the two cores are busy either way, so a run is neither faster nor
  /// measurably less accurate. Off: one thread, one frame less of delay each.
  bool pipeline_preprocessing = true;
  /// System.liveCamera: the frames come from a live camera at its frame rate
  /// (mono_fw --realtime replays a sequence so, and sets it). Then, in the
  /// threaded mode, while the frames fall behind the camera (System's
  /// LatenessMonitor: from a frame more than 100 ms late to one less than
  /// 33 ms late) Tracking makes keyframes at TrackingOptions'
  /// behind_camera_ref_ratio instead of ref_ratio: fewer, so that the mapper
  /// leaves the camera-rate threads the CPU they need, and only then. At
  /// 1920x1080 / 2000 features on two cores this keeps 30 FPS where every
  /// keyframe ORB-SLAM3's policy asks for falls seconds behind; where the
  /// camera is kept up with anyway nothing changes (README, "Benchmarks").
  bool live_camera = false;
  /// System.backgroundThreadNice: nice increment (0-19) of the local mapping
  /// and loop closing threads, so that the threads running at the camera's
  /// frame rate (tracking, the front-end) get the cores first and the mapper
  /// takes what is left (a keyframe is inserted only while it is idle, so it
  /// then maps fewer keyframes rather than falling behind), all the time,
  /// where liveCamera sheds keyframes only while behind (and costs less
  /// accuracy). 0 by default: offline the front-end always has a frame to
  /// work on, and a niced mapper left the 1280x720 bar circles too few
  /// keyframes to track (lost, 2 maps).
  int background_thread_nice = 0;
  /// System.pipelineExtraction: run ORB extraction in a thread of its own,
  /// one frame ahead of tracking (the same features, one frame more of
  /// delay); with pipelinePreprocessing the tracking thread only tracks. On by
  /// default, see pipelinePreprocessing.
  bool pipeline_extraction = true;
  /// System.localizationOnly: track against the loaded maps only, as
  /// ORB-SLAM3's ActivateLocalizationMode: no initialization, no keyframe,
  /// nothing of the maps changed (local mapping and loop closing stay idle);
  /// where the map is out of view, visual odometry until it is seen again.
  /// mono_fw --localization sets it.
  bool localization_only = false;
  /// System.LoadAtlasFromFile: an atlas file (slam/atlas_file.h) whose maps
  /// are loaded before the first frame; empty: none. The path as given
  /// (ORB-SLAM3 appends ".osa" to a name in the current folder; we do not,
  /// and its .osa files are not ours). mono_fw --load-map wins over it.
  std::string load_atlas_from_file;
  /// System.SaveAtlasToFile: where the maps are saved after the run; empty:
  /// not saved. mono_fw --save-map wins over it.
  std::string save_atlas_to_file;

  OptionProblems Problems() const {
    OptionChecker c;
    c.RequireIn(seed, 0, std::numeric_limits<int>::max(), "System.seed");
    c.RequireIn(background_thread_nice, 0, 19, "System.backgroundThreadNice");  // Linux nice values.
    return c.Problems();
  }
  /// Throws Error listing every problem.
  void Check() const { ThrowIfProblems(Problems()); }
};

}  // namespace fwslam
