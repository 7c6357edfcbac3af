#include "fwslam/viewer/viewer.h"

#include <algorithm>
#include <chrono>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/core/thread_name.h"
#include "fwslam/core/thread_priority.h"
#include "fwslam/map/frame.h"

namespace fwslam {
namespace {

constexpr size_t kFrameChannel = 0;
constexpr size_t kMapChannel = 1;
constexpr size_t kChannels = 2;
constexpr size_t kFpsWindow = 30;  ///< Calls over which the FPS is measured.
constexpr double kMsPerSecond = 1000.0;
/// The viewer threads' nice value above the caller's (the page can wait).
constexpr int kViewerNice = 10;

std::vector<cv::Point2f> MatchedKeypoints(const Frame& frame) {
  std::vector<cv::Point2f> points;
  const std::vector<cv::KeyPoint>& keypoints = frame.Features().Keypoints();
  const std::vector<std::shared_ptr<MapPoint>>& matches = frame.MapPoints();
  for (size_t i = 0; i < keypoints.size() && i < matches.size(); ++i) {
    if (matches[i] && !frame.IsOutlier(i)) points.push_back(keypoints[i].pt);
  }
  return points;
}

}  // namespace

void ViewerOptions::Check() const {
  if (!(frame_rate_hz > 0)) throw Error("ViewerOptions: frame_rate_hz must be > 0");
  if (!(map_rate_hz > 0)) throw Error("ViewerOptions: map_rate_hz must be > 0");
  if (image_width < 16) throw Error("ViewerOptions: image_width must be >= 16");
  if (jpeg_quality < 0 || jpeg_quality > 100) throw Error("ViewerOptions: jpeg_quality must be 0-100");
  if (min_covisibility_weight < 1) throw Error("ViewerOptions: min_covisibility_weight must be >= 1");
}

Viewer::Viewer(const ViewerOptions& options, const System& system)
    : options_((options.Check(), options)),
      system_(system),
      broadcaster_(kChannels),
      server_(options.address, broadcaster_) {
  recent_ms_.reserve(kFpsWindow);
  producer_ = std::thread([this] {
    NameCurrentThread("fw_viewer");
    // Below tracking: what it does can wait for the cores.
    LowerCurrentThreadPriority(kViewerNice);
    Produce();
  });
}

Viewer::~Viewer() { Stop(); }

void Viewer::Stop() {
  if (stopped_) return;
  stopped_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  finished_.notify_all();
  if (producer_.joinable()) producer_.join();
  server_.Stop();
}

double Viewer::RecentFps() const {
  if (recent_ms_.size() < 2) return 0.0;
  const size_t newest = (recent_next_ + recent_ms_.size() - 1) % recent_ms_.size();
  const size_t oldest = recent_ms_.size() < kFpsWindow ? 0 : recent_next_;
  const double span_ms = recent_ms_[newest] - recent_ms_[oldest];
  return span_ms > 0 ? kMsPerSecond * static_cast<double>(recent_ms_.size() - 1) / span_ms : 0.0;
}

void Viewer::OnTrackedFrame(const TrackedFrameView& view) {
  const Timer cost;
  const double now_ms = clock_.ElapsedMs();
  if (recent_ms_.size() < kFpsWindow) {
    recent_ms_.push_back(now_ms);
  } else {
    recent_ms_[recent_next_] = now_ms;
  }
  recent_next_ = (recent_next_ + 1) % kFpsWindow;

  // The last frame, kept for Finish(): numbers and an image header.
  const TrackedFrame& result = view.result;
  ViewerFrameState& state = last_.state;
  state.frame = result.index;
  state.timestamp = result.timestamp;
  state.state = ToString(result.state);
  state.T_w_c = result.T_c_w ? std::optional<SE3>(result.T_c_w->inverse()) : std::nullopt;
  state.features = result.num_features;
  state.matches = result.num_map_matches;
  state.flapping_hz = result.flapping_hz;
  state.keyframes = result.map_keyframes;
  state.map_points = result.map_points;
  last_.image = view.input.grey;
  last_.keypoints.clear();

  const bool open = broadcaster_.Readers() > 0;
  double summary_ms = -1.0;
  const bool frame_due = open && now_ms - last_frame_sent_ms_ >= kMsPerSecond / options_.frame_rate_hz;
  if (frame_due) {
    last_frame_sent_ms_ = now_ms;
    if (now_ms - last_summary_ms_ >= kMsPerSecond / options_.map_rate_hz) {
      last_summary_ms_ = now_ms;
      const Timer summary_timer;
      const SystemSummary summary = system_.Summary();
      summary_ms = summary_timer.ElapsedMs();
      loops_ = summary.loops.size();
      merges_ = summary.merges.size();
      maps_ = summary.maps;
      initializations_ = summary.initializations;
      relocalizations_ = summary.relocalizations;
      state.map = summary.active_map.value();
    }
    state.fps = RecentFps();
    state.loops = loops_;
    state.merges = merges_;
    state.maps = maps_;
    state.initializations = initializations_;
    state.relocalizations = relocalizations_;
    if (view.frame) last_.keypoints = MatchedKeypoints(*view.frame);
    // No notify: the producer looks at the mailbox at the frame rate. A
    // notify is a system call, and on a loaded machine returning from it
    // cost the tracking thread 2-25 ms about one time in three (measured).
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (lock.owns_lock()) {
      pending_ = last_;  // A newer frame replaces one the producer has not taken.
    } else {
      ++frames_dropped_;  // The producer holds the mailbox this instant: tracking does not wait.
    }
  }
  const double ms = cost.ElapsedMs();
  StageTimes times;
  times.Add("observe", ms);
  if (open) times.Add("observe_open", ms);
  if (summary_ms >= 0) times.Add("summary", summary_ms);
  ++frames_seen_;
  caller_statistics_.Add(times);
}

void Viewer::Finish(const std::string& outcome) {
  if (stopped_) return;
  const SystemSummary summary = system_.Summary();
  FrameJob last = last_;
  last.state.run = outcome;
  last.state.fps = RecentFps();
  last.state.loops = summary.loops.size();
  last.state.merges = summary.merges.size();
  last.state.maps = summary.maps;
  last.state.initializations = summary.initializations;
  last.state.relocalizations = summary.relocalizations;
  last.state.map = summary.active_map.value();
  std::unique_lock<std::mutex> lock(mutex_);
  finish_ = std::move(last);
  wake_.notify_one();
  finished_.wait(lock, [this] { return finish_done_ || stop_; });
}

ViewerStatistics Viewer::Statistics() const {
  ViewerStatistics copy;
  {
    std::lock_guard<std::mutex> lock(statistics_mutex_);
    copy = statistics_;
  }
  copy.frames_seen = frames_seen_;
  copy.frames_dropped = frames_dropped_;
  copy.caller = caller_statistics_;
  return copy;
}

void Viewer::Produce() {
  using Clock = std::chrono::steady_clock;
  const auto map_period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options_.map_rate_hz));
  const auto frame_period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options_.frame_rate_hz));
  Clock::time_point next_map = Clock::now();
  bool finished = false;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    if (finished) {
      wake_.wait(lock, [this] { return stop_; });
      break;
    }
    // Woken by Finish() and Stop(); frames are looked for at the frame rate.
    wake_.wait_until(lock, std::min(next_map, Clock::now() + frame_period),
                     [this] { return stop_ || pending_ || finish_; });
    if (stop_) break;
    std::optional<FrameJob> job = std::move(pending_);
    pending_.reset();
    std::optional<FrameJob> finish = std::move(finish_);
    finish_.reset();
    lock.unlock();
    if (job) PublishFrame(std::move(*job));
    const bool map_due = Clock::now() >= next_map;
    if (finish || (map_due && broadcaster_.Readers() > 0)) PublishMaps();
    if (map_due) next_map = Clock::now() + map_period;
    if (finish) PublishFrame(std::move(*finish));
    lock.lock();
    if (finish) {
      finished = true;
      finish_done_ = true;
      finished_.notify_all();
    }
  }
}

void Viewer::PublishFrame(FrameJob job) {
  const Timer timer;
  ViewerFrameState& state = job.state;
  if (!job.image.empty()) {
    const double scale = std::min(1.0, static_cast<double>(options_.image_width) / job.image.cols);
    cv::Mat small = job.image;
    if (scale < 1.0) {
      cv::resize(job.image, small,
                 cv::Size(options_.image_width, std::max(1, static_cast<int>(job.image.rows * scale + 0.5))), 0, 0,
                 cv::INTER_AREA);
    }
    std::vector<uint8_t> jpeg;
    if (cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality})) {
      state.jpeg.assign(jpeg.begin(), jpeg.end());
      state.image_size = small.size();
      const float sx = static_cast<float>(small.cols) / job.image.cols;
      const float sy = static_cast<float>(small.rows) / job.image.rows;
      state.keypoints.clear();
      for (const cv::Point2f& p : job.keypoints) state.keypoints.emplace_back(p.x * sx, p.y * sy);
    }
  }
  broadcaster_.Publish(kFrameChannel, ServerSentEvent("frame", EncodeFrameMessage(state)));
  StageTimes times;
  times.Add("frame", timer.ElapsedMs());
  std::lock_guard<std::mutex> lock(statistics_mutex_);
  ++statistics_.frames_sent;
  statistics_.producer.Add(times);
}

void Viewer::PublishMaps() {
  const Timer timer;
  const Atlas& atlas = system_.GetAtlas();
  const MapId active = atlas.ActiveMap()->Id();
  std::vector<ViewerMap> maps;
  std::vector<CachedMap> cached;
  for (const std::shared_ptr<Map>& map : atlas.GetAllMaps()) {
    try {
      if (map->Id() == active) {
        maps.push_back({system_.MapGraph(map->Id(), options_.min_covisibility_weight), true});
        continue;
      }
      const size_t keyframes = map->NumKeyFrames();
      const size_t points = map->NumMapPoints();
      if (keyframes == 0) continue;
      auto same = std::find_if(cached_maps_.begin(), cached_maps_.end(), [&](const CachedMap& c) {
        return c.id == map->Id().value() && c.keyframes == keyframes && c.points == points;
      });
      CachedMap entry = same != cached_maps_.end()
                            ? std::move(*same)
                            : CachedMap{map->Id().value(), keyframes, points,
                                        system_.MapGraph(map->Id(), options_.min_covisibility_weight)};
      maps.push_back({entry.graph, false});
      cached.push_back(std::move(entry));
    } catch (const Error&) {
      // The map was dropped meanwhile (a discarded young map): not shown.
    }
  }
  cached_maps_ = std::move(cached);
  broadcaster_.Publish(kMapChannel, ServerSentEvent("map", EncodeMapMessage(maps)));
  StageTimes times;
  times.Add("map", timer.ElapsedMs());
  std::lock_guard<std::mutex> lock(statistics_mutex_);
  ++statistics_.maps_sent;
  statistics_.producer.Add(times);
}

}  // namespace fwslam
