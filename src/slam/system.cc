#include "fwslam/slam/system.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <thread>

#include "fwslam/core/error.h"
#include "fwslam/map/map_builder.h"

namespace fwslam {

System::System(const std::string& vocabulary_path, const SystemSettings& settings) : settings_(settings) {
  settings_.Check();
  if (!vocabulary_path.empty()) {
    vocabulary_ = OrbVocabulary::Load(vocabulary_path);
    database_ = std::make_shared<KeyFrameDatabase>(vocabulary_);
  }
  const bool threaded = !settings_.system.deterministic;
  atlas_ = std::make_shared<Atlas>();
  // The options arrive complete: the values derived from other sections
  // (thread nice, Ceres threads, LoopClosing's covisibility weight) are set by
  // the settings loader (config/system_settings.h, ApplyDerivedOptions).
  local_mapping_ = std::make_unique<LocalMapping>(
      settings_.mapping, settings_.matcher, threaded,
      [this](MappedKeyFrame keyframe) { loop_closing_->InsertKeyFrame(std::move(keyframe)); }, database_);
  loop_closing_ = std::make_unique<LoopClosing>(settings_.loop_closing, settings_.matcher, threaded, database_,
                                                local_mapping_.get(), atlas_, settings_.merging);
  tracking_ = std::make_unique<Tracking>(settings_, atlas_, *local_mapping_, database_);
  front_end_ = std::make_unique<FrontEnd>(settings_.preprocess, *settings_.camera, settings_.fps, settings_.orb,
                                          settings_.system.pipeline_preprocessing,
                                          settings_.system.pipeline_extraction);
}

System::~System() {
  // A destructor must not throw; a caller who wants Flush's error calls Shutdown().
  try {
    Shutdown();
  } catch (...) {
  }
}

std::optional<SE3> System::TrackMonocular(const cv::Mat& image, double timestamp) {
  if (shut_down_) throw Error("System::TrackMonocular: called after Shutdown()");
  // A camera that repeats or steps back its clock: the frame is not tracked
  // (the motion model and the stabilizer need time to go forward).
  if (!std::isfinite(timestamp) || (last_timestamp_ && !(timestamp > *last_timestamp_))) {
    ++frames_out_of_order_;
    return std::nullopt;
  }
  last_timestamp_ = timestamp;
  ++frames_pushed_;
  if (settings_.system.live_camera && !settings_.system.deterministic) {
    tracking_->SetBehindCamera(camera_lateness_.Update(timestamp, clock_.ElapsedMs()));
  }
  return TrackReleased(front_end_->Push(image, timestamp));
}

std::optional<SE3> System::TrackReleased(std::vector<ExtractedFrame> frames) {
  std::optional<SE3> pose;
  for (ExtractedFrame& frame : frames) {
    if (observer_) observer_(frame.input);
    if (!tracked_observer_) {
      tracked_frames_.push_back(tracking_->Track(std::move(frame)));
    } else {
      const PreprocessedFrame input = frame.input;  // Image headers only: Track takes the frame.
      tracked_frames_.push_back(tracking_->Track(std::move(frame)));
      const TrackedFrame& result = tracked_frames_.back();
      const std::optional<Frame>& last = tracking_->LastFrame();
      const bool kept = result.T_c_w && last && last->Timestamp() == result.timestamp;
      tracked_observer_(TrackedFrameView{input, result, kept ? &*last : nullptr});
    }
    pose = tracked_frames_.back().T_c_w;
  }
  return pose;
}

void System::Shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  // The threads stop even when tracking the last frames throws.
  std::exception_ptr flush_error;
  try {
    TrackReleased(front_end_->Flush());
    tracking_->FinishFlight();
  } catch (...) {
    flush_error = std::current_exception();
  }
  local_mapping_->Shutdown();
  loop_closing_->Shutdown();
  if (flush_error) std::rethrow_exception(flush_error);
}

AtlasFingerprints System::Fingerprints() const {
  AtlasFingerprints fingerprints;
  fingerprints.vocabulary = vocabulary_ ? VocabularyFingerprint(*vocabulary_) : 0;
  fingerprints.camera = CameraFingerprint(*settings_.camera);
  return fingerprints;
}

void System::LoadAtlas(const std::string& path) {
  if (frames_pushed_ > 0 || shut_down_) ThrowInputError(path, "an atlas can only be loaded before the first frame");
  const AtlasFileContents contents = ReadAtlasFile(path);
  const AtlasFingerprints expected = Fingerprints();
  if (contents.fingerprints.vocabulary != expected.vocabulary) {
    ThrowInputError(path, !vocabulary_ ? "made with a vocabulary; load it with the same vocabulary"
                                       : "made with another vocabulary");
  }
  if (contents.fingerprints.camera != expected.camera) {
    ThrowInputError(path, "made with other camera intrinsics or lens (" + settings_.camera->Describe() + " here)");
  }
  try {
    atlas_->LoadMaps(contents.maps, contents.next_ids);
  } catch (const Error& error) {
    ThrowInputError(path, error.what());
  }
  if (database_) {
    std::vector<std::shared_ptr<KeyFrame>> keyframes;
    for (const std::shared_ptr<Map>& map : atlas_->GetAllMaps()) {
      for (const std::shared_ptr<KeyFrame>& keyframe : map->GetAllKeyFrames()) keyframes.push_back(keyframe);
    }
    // The bag of words is recomputed, not stored: on every core, half of the load time.
    std::vector<BowFeatures> bows(keyframes.size());
    std::atomic<size_t> next{0};
    const auto work = [&] {
      for (size_t i = next++; i < keyframes.size(); i = next++) bows[i] = vocabulary_->Compute(keyframes[i]->Features());
    };
    std::vector<std::thread> workers(std::max(1u, std::thread::hardware_concurrency()) - 1);
    for (std::thread& worker : workers) worker = std::thread(work);
    work();
    for (std::thread& worker : workers) worker.join();
    for (size_t i = 0; i < keyframes.size(); ++i) database_->Add(keyframes[i], std::move(bows[i]));
    tracking_->UseLoadedMaps();
  }
}

void System::SaveAtlas(const std::string& path) const {
  if (!shut_down_) throw Error(path + ": the atlas is saved after System::Shutdown()");
  AtlasFileContents contents;
  contents.fingerprints = Fingerprints();
  contents.next_ids = atlas_->PeekNextIds();
  const std::shared_ptr<Map> active = atlas_->ActiveMap();
  for (const std::shared_ptr<Map>& map : atlas_->GetAllMaps()) {
    if (map->NumKeyFrames() == 0) continue;
    std::lock_guard<std::mutex> lock(map->UpdateMutex());
    contents.maps.push_back(MapBuilder::Snapshot(*map));
    if (map == active) contents.active_map = map->Id();
  }
  WriteAtlasFile(path, contents);
}

std::vector<StampedPose> System::GetTrajectory() const {
  return tracking_->Trajectory().CameraTrajectory(*atlas_->ActiveMap());
}

std::vector<StampedPose> System::GetKeyFrameTrajectory() const {
  return tracking_->Trajectory().KeyFrameTrajectory(*atlas_->ActiveMap());
}

std::vector<StampedPose> System::GetTrajectory(MapId map) const {
  return tracking_->Trajectory().CameraTrajectory(*atlas_->GetMap(map));
}

std::vector<StampedPose> System::GetKeyFrameTrajectory(MapId map) const {
  return tracking_->Trajectory().KeyFrameTrajectory(*atlas_->GetMap(map));
}

MapId System::MainMapId() const {
  const TrajectoryRecorder& recorder = tracking_->Trajectory();
  const std::shared_ptr<Map> active = atlas_->ActiveMap();
  MapId main = active->Id();
  size_t most = recorder.NumTracked(*active);
  for (const std::shared_ptr<Map>& map : atlas_->GetAllMaps()) {
    const size_t tracked = recorder.NumTracked(*map);
    if (tracked > most) {
      most = tracked;
      main = map->Id();
    }
  }
  return main;
}

SystemSummary System::Summary() const {
  SystemSummary s;
  s.initializations = tracking_->NumInitializations();
  s.first_tracked_index = tracking_->FirstTrackedIndex();
  s.relocalizations = tracking_->NumRelocalizations();
  s.tracking = tracking_->Statistics();
  s.relocalization_attempts = tracking_->RelocalizationAttemptStatistics();
  s.relocalization_successes = tracking_->RelocalizationStatistics();
  s.mapping = local_mapping_->Statistics();
  s.keyframes_mapped = local_mapping_->NumProcessed();
  s.loop_closing = loop_closing_->Statistics();
  s.loop_corrections = loop_closing_->CorrectionStatistics();
  s.loops = loop_closing_->Loops();
  s.map_merging = loop_closing_->MergeStatistics();
  s.merges = loop_closing_->Merges();
  s.scale_collapses = tracking_->ScaleCollapses();
  s.maps = atlas_->NumMaps();
  const std::shared_ptr<Map> active = atlas_->ActiveMap();
  s.active_map = active->Id();
  s.active_keyframes = active->NumKeyFrames();
  s.frames_out_of_order = frames_out_of_order_;
  return s;
}

MapSnapshot System::ActiveMapSnapshot() const { return Snapshot(atlas_->ActiveMap()->Id()); }

MapSnapshot System::Snapshot(MapId map) const {
  MapSnapshot snapshot;
  const std::shared_ptr<Map> chosen = atlas_->GetMap(map);
  snapshot.id = chosen->Id();
  snapshot.keyframes = tracking_->Trajectory().KeyFrameTrajectory(*chosen);
  for (const std::shared_ptr<MapPoint>& point : chosen->GetAllMapPoints()) {
    if (!point->IsBad()) snapshot.points.push_back(point->Position());
  }
  return snapshot;
}

MapGraphSnapshot System::MapGraph(MapId map, int min_covisibility_weight) const {
  MapGraphSnapshot graph;
  const std::shared_ptr<Map> chosen = atlas_->GetMap(map);
  graph.id = chosen->Id();
  for (const std::shared_ptr<KeyFrame>& keyframe : chosen->GetAllKeyFrames()) {
    KeyFrameNode node;
    node.id = keyframe->Id();
    node.timestamp = keyframe->Timestamp();
    node.T_w_c = RealFromVirtual(keyframe->T_c_w(), keyframe->R_virtual_real()).inverse();
    if (const std::shared_ptr<KeyFrame> parent = keyframe->GetParent()) node.parent = parent->Id();
    for (const auto& [other, weight] : keyframe->GetConnectionWeights()) {
      if (weight >= min_covisibility_weight) node.covisibles.emplace_back(other, weight);
    }
    for (const std::shared_ptr<KeyFrame>& other : keyframe->GetLoopEdges()) node.loops.push_back(other->Id());
    graph.keyframes.push_back(std::move(node));
  }
  for (const std::shared_ptr<MapPoint>& point : chosen->GetAllMapPoints()) {
    if (!point->IsBad()) graph.points.push_back(point->Position());
  }
  return graph;
}

void System::SaveTrajectoryTUM(const std::string& path) const { WriteTumTrajectory(path, GetTrajectory()); }

void System::SaveKeyFrameTrajectoryTUM(const std::string& path) const {
  WriteTumTrajectory(path, GetKeyFrameTrajectory());
}

}  // namespace fwslam
