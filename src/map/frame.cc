#include "fwslam/map/frame.h"

#include <string>

#include "fwslam/core/error.h"

namespace fwslam {

Frame::Frame(FrameId id, double timestamp, FrameFeatures features,
             const PinholeIntrinsics& intrinsics, int width, int height,
             const FrameOptions& options)
    : Frame(id, timestamp,
            std::make_shared<const FeatureSet>(std::move(features), intrinsics, width, height,
                                               options)) {}

Frame::Frame(FrameId id, double timestamp, FrameFeatures features, const CameraModel& lens,
             const FrameOptions& options)
    : Frame(id, timestamp, std::make_shared<const FeatureSet>(std::move(features), lens, options)) {}

Frame::Frame(FrameId id, double timestamp, std::shared_ptr<const FeatureSet> features)
    : id_(id), timestamp_(timestamp), features_(std::move(features)) {
  if (!features_) throw Error("Frame: null FeatureSet");
  map_points_.assign(features_->NumFeatures(), nullptr);
  outliers_.assign(features_->NumFeatures(), 0);
}

void Frame::SetMapPoint(size_t i, std::shared_ptr<MapPoint> point) {
  map_points_.at(i) = std::move(point);
  outliers_[i] = 0;
}

void Frame::ClearMapPoint(size_t i) {
  map_points_.at(i).reset();
  outliers_[i] = 0;
}

int Frame::NumTrackedPoints() const {
  int count = 0;
  for (size_t i = 0; i < map_points_.size(); ++i) {
    if (map_points_[i] && !outliers_[i]) ++count;
  }
  return count;
}

const SE3& Frame::T_c_w() const {
  if (!T_c_w_) throw Error("Frame " + std::to_string(id_.value()) + ": pose not set");
  return *T_c_w_;
}

}  // namespace fwslam
