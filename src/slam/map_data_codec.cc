#include "fwslam/slam/map_data_codec.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

#include "fwslam/core/error.h"

namespace fwslam {
namespace {

// Smallest encoded size of one record of each list, so that a count read
// from the file is bounded by the bytes left before anything is allocated.
constexpr size_t kKeyPointBytes = 5 * sizeof(float) + 2 * sizeof(int32_t);
constexpr size_t kPoseBytes = 12 * sizeof(double);
constexpr size_t kMinKeyFrameBytes = 3 * sizeof(uint64_t) + kPoseBytes + 10 * sizeof(double) + 1;
constexpr size_t kMinPointBytes = 2 * sizeof(uint64_t) + 8 * sizeof(double) + 2 + 2 * sizeof(int32_t);
constexpr size_t kObservationBytes = 3 * sizeof(uint64_t);
constexpr size_t kCovisibilityBytes = 2 * sizeof(uint64_t) + sizeof(int32_t);
constexpr size_t kEdgeBytes = 2 * sizeof(uint64_t);
constexpr size_t kErasedBytes = 2 * sizeof(uint64_t) + kPoseBytes + 2 * sizeof(double);

// ---- Writing ----

void PutPose(const SE3& T, BinaryWriter* out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out->Put<double>(T.linear()(r, c));
  }
  for (int r = 0; r < 3; ++r) out->Put<double>(T.translation()(r));
}

void PutMat3(const Mat3& R, BinaryWriter* out) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out->Put<double>(R(r, c));
  }
}

void PutVec3(const Vec3& v, BinaryWriter* out) {
  for (int r = 0; r < 3; ++r) out->Put<double>(v(r));
}

void PutKeyPoints(const std::vector<cv::KeyPoint>& keypoints, BinaryWriter* out) {
  out->Put<uint64_t>(keypoints.size());
  for (const cv::KeyPoint& kp : keypoints) {
    out->Put<float>(kp.pt.x);
    out->Put<float>(kp.pt.y);
    out->Put<float>(kp.size);
    out->Put<float>(kp.angle);
    out->Put<float>(kp.response);
    out->Put<int32_t>(kp.octave);
    out->Put<int32_t>(kp.class_id);
  }
}

void PutFeatures(const FeatureSetData& features, BinaryWriter* out) {
  PutKeyPoints(features.keypoints, out);
  PutKeyPoints(features.undistorted_keypoints, out);
  const cv::Mat& descriptors = features.descriptors;
  out->Put<uint64_t>(static_cast<uint64_t>(descriptors.rows));
  for (int row = 0; row < descriptors.rows; ++row) {
    const uint8_t* bytes = descriptors.ptr<uint8_t>(row);
    for (int b = 0; b < kDescriptorBytes; ++b) out->Put<uint8_t>(bytes[b]);
  }
  out->PutVector(features.pyramid.scale_factors);
  out->PutVector(features.pyramid.level_sigma2);
  const PinholeIntrinsics& K = features.intrinsics;
  for (double value : {K.fx, K.fy, K.cx, K.cy}) out->Put<double>(value);
  const ImageBounds& bounds = features.bounds;
  for (double value : {bounds.min_x, bounds.max_x, bounds.min_y, bounds.max_y}) out->Put<double>(value);
  out->Put<int32_t>(features.grid_cols);
  out->Put<int32_t>(features.grid_rows);
}

void PutKeyFrame(const KeyFrameData& keyframe, BinaryWriter* out) {
  out->Put<uint64_t>(keyframe.id.value());
  out->Put<uint64_t>(keyframe.source_frame_id.value());
  out->Put<double>(keyframe.timestamp);
  PutPose(keyframe.T_c_w, out);
  out->Put<double>(keyframe.map_scale);
  PutMat3(keyframe.R_virtual_real, out);
  out->Put<uint8_t>(keyframe.is_protected ? 1 : 0);
  PutFeatures(keyframe.features->Data(), out);
}

void PutPoint(const MapPointData& point, BinaryWriter* out) {
  out->Put<uint64_t>(point.id.value());
  out->Put<uint64_t>(point.first_keyframe_id.value());
  PutVec3(point.position_w, out);
  PutVec3(point.normal, out);
  out->Put<double>(point.min_distance);
  out->Put<double>(point.max_distance);
  out->Put<uint8_t>(point.descriptor ? 1 : 0);
  if (point.descriptor) {
    for (uint8_t byte : *point.descriptor) out->Put<uint8_t>(byte);
  }
  out->Put<uint8_t>(point.reference_keyframe ? 1 : 0);
  if (point.reference_keyframe) out->Put<uint64_t>(point.reference_keyframe->value());
  out->Put<int32_t>(point.visible);
  out->Put<int32_t>(point.found);
}

// ---- Reading ----

/// Reads fields of one map, naming it in every error.
class MapDecoder {
 public:
  explicit MapDecoder(BinaryReader* in) : in_(*in) {}

  MapData Decode() {
    MapData map;
    map.id = MapId(in_.Get<uint64_t>());
    where_ = "map " + std::to_string(map.id.value()) + ": ";
    if (Flag("root")) map.root = KeyFrameId(in_.Get<uint64_t>());
    const size_t keyframes = Count(kMinKeyFrameBytes);
    map.keyframes.reserve(keyframes);
    for (size_t i = 0; i < keyframes; ++i) map.keyframes.push_back(KeyFrame());
    const size_t points = Count(kMinPointBytes);
    map.points.reserve(points);
    for (size_t i = 0; i < points; ++i) map.points.push_back(Point());
    map.observations.resize(Count(kObservationBytes));
    for (ObservationData& o : map.observations) {
      o.keyframe = KeyFrameId(in_.Get<uint64_t>());
      o.index = static_cast<size_t>(in_.Get<uint64_t>());
      o.point = MapPointId(in_.Get<uint64_t>());
    }
    map.covisibility.resize(Count(kCovisibilityBytes));
    for (CovisibilityData& c : map.covisibility) {
      c.keyframe = KeyFrameId(in_.Get<uint64_t>());
      c.other = KeyFrameId(in_.Get<uint64_t>());
      c.weight = in_.Get<int32_t>();
    }
    map.spanning_tree.resize(Count(kEdgeBytes));
    for (SpanningTreeData& s : map.spanning_tree) {
      s.child = KeyFrameId(in_.Get<uint64_t>());
      s.parent = KeyFrameId(in_.Get<uint64_t>());
    }
    map.loop_edges.resize(Count(kEdgeBytes));
    for (LoopEdgeData& l : map.loop_edges) {
      l.keyframe = KeyFrameId(in_.Get<uint64_t>());
      l.other = KeyFrameId(in_.Get<uint64_t>());
    }
    map.erased_keyframes.resize(Count(kErasedBytes));
    for (ErasedKeyFrame& e : map.erased_keyframes) {
      e.id = KeyFrameId(in_.Get<uint64_t>());
      e.parent = KeyFrameId(in_.Get<uint64_t>());
      e.T_c_parent = Pose("erased keyframe pose");
      e.map_scale = in_.Get<double>();
      e.parent_map_scale = in_.Get<double>();
    }
    return map;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const { in_.Fail(where_ + what); }

  size_t Count(size_t record_bytes) { return in_.GetCount(record_bytes); }

  bool Flag(const char* name) {
    const uint8_t value = in_.Get<uint8_t>();
    if (value > 1) Fail(std::string("bad flag '") + name + "' (" + std::to_string(value) + ")");
    return value == 1;
  }

  double Finite(const char* name) {
    const double value = in_.Get<double>();
    if (!std::isfinite(value)) Fail(std::string("non-finite ") + name);
    return value;
  }

  Mat3 Matrix(const char* name) {
    Mat3 R;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R(r, c) = Finite(name);
    }
    return R;
  }

  Vec3 Vector(const char* name) { return {Finite(name), Finite(name), Finite(name)}; }

  SE3 Pose(const char* name) {
    SE3 T = SE3::Identity();
    T.linear() = Matrix(name);
    T.translation() = Vector(name);
    return T;
  }

  std::vector<cv::KeyPoint> KeyPoints() {
    std::vector<cv::KeyPoint> keypoints(Count(kKeyPointBytes));
    // One block: a field at a time through memcpy (the file's records are packed).
    const uint8_t* p = in_.GetBytes(keypoints.size() * kKeyPointBytes);
    const auto next = [&p](auto* field) {
      std::memcpy(field, p, sizeof(*field));
      p += sizeof(*field);
    };
    for (cv::KeyPoint& kp : keypoints) {
      next(&kp.pt.x);
      next(&kp.pt.y);
      next(&kp.size);
      next(&kp.angle);
      next(&kp.response);
      int32_t octave = 0, class_id = 0;
      next(&octave);
      next(&class_id);
      kp.octave = octave;
      kp.class_id = class_id;
    }
    return keypoints;
  }

  FeatureSetData Features() {
    FeatureSetData features;
    features.keypoints = KeyPoints();
    features.undistorted_keypoints = KeyPoints();
    const size_t rows = Count(kDescriptorBytes);
    if (rows != features.keypoints.size()) Fail("descriptor count differs from the keypoint count");
    if (rows > static_cast<size_t>(std::numeric_limits<int>::max())) Fail("too many descriptors");
    features.descriptors.create(static_cast<int>(rows), kDescriptorBytes, CV_8U);  // Continuous.
    if (rows > 0) std::memcpy(features.descriptors.data, in_.GetBytes(rows * kDescriptorBytes), rows * kDescriptorBytes);
    features.pyramid.scale_factors = in_.GetVector<double>();
    features.pyramid.level_sigma2 = in_.GetVector<double>();
    PinholeIntrinsics& K = features.intrinsics;
    K.fx = Finite("fx");
    K.fy = Finite("fy");
    K.cx = Finite("cx");
    K.cy = Finite("cy");
    ImageBounds& bounds = features.bounds;
    bounds.min_x = Finite("image bounds");
    bounds.max_x = Finite("image bounds");
    bounds.min_y = Finite("image bounds");
    bounds.max_y = Finite("image bounds");
    features.grid_cols = in_.Get<int32_t>();
    features.grid_rows = in_.Get<int32_t>();
    return features;
  }

  KeyFrameData KeyFrame() {
    KeyFrameData keyframe;
    keyframe.id = KeyFrameId(in_.Get<uint64_t>());
    keyframe.source_frame_id = FrameId(in_.Get<uint64_t>());
    keyframe.timestamp = Finite("timestamp");
    keyframe.T_c_w = Pose("keyframe pose");
    keyframe.map_scale = Finite("keyframe scale");
    keyframe.R_virtual_real = Matrix("real-from-virtual rotation");
    keyframe.is_protected = Flag("protected");
    FeatureSetData features = Features();
    try {
      keyframe.features = std::make_shared<const FeatureSet>(std::move(features));
    } catch (const Error& error) {
      Fail("keyframe " + std::to_string(keyframe.id.value()) + ": " + error.what());
    }
    return keyframe;
  }

  MapPointData Point() {
    MapPointData point;
    point.id = MapPointId(in_.Get<uint64_t>());
    point.first_keyframe_id = KeyFrameId(in_.Get<uint64_t>());
    point.position_w = Vector("point position");
    point.normal = Vector("point normal");
    point.min_distance = Finite("point distance");
    point.max_distance = Finite("point distance");
    if (Flag("descriptor")) {
      point.descriptor.emplace();
      for (uint8_t& byte : *point.descriptor) byte = in_.Get<uint8_t>();
    }
    if (Flag("reference keyframe")) point.reference_keyframe = KeyFrameId(in_.Get<uint64_t>());
    point.visible = in_.Get<int32_t>();
    point.found = in_.Get<int32_t>();
    return point;
  }

  BinaryReader& in_;
  std::string where_;
};

}  // namespace

void EncodeMapData(const MapData& map, BinaryWriter* out) {
  out->Put<uint64_t>(map.id.value());
  out->Put<uint8_t>(map.root ? 1 : 0);
  if (map.root) out->Put<uint64_t>(map.root->value());
  out->Put<uint64_t>(map.keyframes.size());
  for (const KeyFrameData& keyframe : map.keyframes) PutKeyFrame(keyframe, out);
  out->Put<uint64_t>(map.points.size());
  for (const MapPointData& point : map.points) PutPoint(point, out);
  out->Put<uint64_t>(map.observations.size());
  for (const ObservationData& o : map.observations) {
    out->Put<uint64_t>(o.keyframe.value());
    out->Put<uint64_t>(o.index);
    out->Put<uint64_t>(o.point.value());
  }
  out->Put<uint64_t>(map.covisibility.size());
  for (const CovisibilityData& c : map.covisibility) {
    out->Put<uint64_t>(c.keyframe.value());
    out->Put<uint64_t>(c.other.value());
    out->Put<int32_t>(c.weight);
  }
  out->Put<uint64_t>(map.spanning_tree.size());
  for (const SpanningTreeData& s : map.spanning_tree) {
    out->Put<uint64_t>(s.child.value());
    out->Put<uint64_t>(s.parent.value());
  }
  out->Put<uint64_t>(map.loop_edges.size());
  for (const LoopEdgeData& l : map.loop_edges) {
    out->Put<uint64_t>(l.keyframe.value());
    out->Put<uint64_t>(l.other.value());
  }
  out->Put<uint64_t>(map.erased_keyframes.size());
  for (const ErasedKeyFrame& e : map.erased_keyframes) {
    out->Put<uint64_t>(e.id.value());
    out->Put<uint64_t>(e.parent.value());
    PutPose(e.T_c_parent, out);
    out->Put<double>(e.map_scale);
    out->Put<double>(e.parent_map_scale);
  }
}

MapData DecodeMapData(BinaryReader* in) { return MapDecoder(in).Decode(); }

}  // namespace fwslam
