#pragma once
// Exact comparisons of map data and of live maps for the tests, each naming
// the first difference it finds (a bare bool would only say "not equal").

#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "fwslam/map/map.h"
#include "fwslam/map/map_data.h"

namespace fwslam::test {

inline bool SameKeyPoint(const cv::KeyPoint& a, const cv::KeyPoint& b) {
  return a.pt.x == b.pt.x && a.pt.y == b.pt.y && a.size == b.size && a.angle == b.angle &&
         a.response == b.response && a.octave == b.octave && a.class_id == b.class_id;
}

inline bool SameKeyPoints(const std::vector<cv::KeyPoint>& a, const std::vector<cv::KeyPoint>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!SameKeyPoint(a[i], b[i])) return false;
  }
  return true;
}

inline bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.rows != b.rows || a.cols != b.cols || a.type() != b.type()) return false;
  for (int r = 0; r < a.rows; ++r) {
    if (std::memcmp(a.ptr(r), b.ptr(r), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

inline ::testing::AssertionResult FeatureSetsEqual(const FeatureSet& x, const FeatureSet& y) {
  const FeatureSetData a = x.Data(), b = y.Data();
  if (!SameKeyPoints(a.keypoints, b.keypoints)) return ::testing::AssertionFailure() << "keypoints differ";
  if (!SameKeyPoints(a.undistorted_keypoints, b.undistorted_keypoints)) {
    return ::testing::AssertionFailure() << "undistorted keypoints differ";
  }
  if (!SameBytes(a.descriptors, b.descriptors)) return ::testing::AssertionFailure() << "descriptors differ";
  if (a.pyramid.scale_factors != b.pyramid.scale_factors || a.pyramid.level_sigma2 != b.pyramid.level_sigma2) {
    return ::testing::AssertionFailure() << "pyramids differ";
  }
  if (a.intrinsics.fx != b.intrinsics.fx || a.intrinsics.fy != b.intrinsics.fy || a.intrinsics.cx != b.intrinsics.cx ||
      a.intrinsics.cy != b.intrinsics.cy) {
    return ::testing::AssertionFailure() << "intrinsics differ";
  }
  if (a.bounds.min_x != b.bounds.min_x || a.bounds.max_x != b.bounds.max_x || a.bounds.min_y != b.bounds.min_y ||
      a.bounds.max_y != b.bounds.max_y) {
    return ::testing::AssertionFailure() << "bounds differ";
  }
  if (a.grid_cols != b.grid_cols || a.grid_rows != b.grid_rows) return ::testing::AssertionFailure() << "grids differ";
  return ::testing::AssertionSuccess();
}

inline ::testing::AssertionResult KeyFrameDataEqual(const KeyFrameData& a, const KeyFrameData& b) {
  auto fail = [&](const char* what) { return ::testing::AssertionFailure() << "keyframe " << a.id << ": " << what; };
  if (a.id != b.id) return fail("ids differ");
  if (a.source_frame_id != b.source_frame_id) return fail("source frames differ");
  if (a.timestamp != b.timestamp) return fail("timestamps differ");
  if (!a.features || !b.features) return fail("features missing");
  if (const auto same = FeatureSetsEqual(*a.features, *b.features); !same) return fail(same.message());
  if (a.T_c_w.matrix() != b.T_c_w.matrix()) return fail("poses differ");
  if (a.map_scale != b.map_scale) return fail("map scales differ");
  if (a.R_virtual_real != b.R_virtual_real) return fail("R_virtual_real differ");
  if (a.is_protected != b.is_protected) return fail("protection differs");
  return ::testing::AssertionSuccess();
}

inline ::testing::AssertionResult MapPointDataEqual(const MapPointData& a, const MapPointData& b) {
  auto fail = [&](const char* what) { return ::testing::AssertionFailure() << "map point " << a.id << ": " << what; };
  if (a.id != b.id) return fail("ids differ");
  if (a.first_keyframe_id != b.first_keyframe_id) return fail("first keyframes differ");
  if (a.position_w != b.position_w) return fail("positions differ");
  if (a.normal != b.normal) return fail("normals differ");
  if (a.min_distance != b.min_distance || a.max_distance != b.max_distance) return fail("distance ranges differ");
  if (a.descriptor != b.descriptor) return fail("descriptors differ");
  if (a.reference_keyframe != b.reference_keyframe) return fail("reference keyframes differ");
  if (a.visible != b.visible || a.found != b.found) return fail("visible/found counts differ");
  return ::testing::AssertionSuccess();
}

inline bool SameRecord(const ErasedKeyFrame& a, const ErasedKeyFrame& b) {
  return a.id == b.id && a.parent == b.parent && a.T_c_parent.matrix() == b.T_c_parent.matrix() &&
         a.map_scale == b.map_scale && a.parent_map_scale == b.parent_map_scale;
}

inline ::testing::AssertionResult MapDataEqual(const MapData& a, const MapData& b) {
  if (a.id != b.id) return ::testing::AssertionFailure() << "map ids differ";
  if (a.root != b.root) return ::testing::AssertionFailure() << "roots differ";
  if (a.keyframes.size() != b.keyframes.size()) return ::testing::AssertionFailure() << "keyframe counts differ";
  for (size_t i = 0; i < a.keyframes.size(); ++i) {
    if (auto same = KeyFrameDataEqual(a.keyframes[i], b.keyframes[i]); !same) return same;
  }
  if (a.points.size() != b.points.size()) return ::testing::AssertionFailure() << "point counts differ";
  for (size_t i = 0; i < a.points.size(); ++i) {
    if (auto same = MapPointDataEqual(a.points[i], b.points[i]); !same) return same;
  }
  auto same_list = [](const auto& x, const auto& y, auto same) {
    if (x.size() != y.size()) return false;
    for (size_t i = 0; i < x.size(); ++i) {
      if (!same(x[i], y[i])) return false;
    }
    return true;
  };
  if (!same_list(a.observations, b.observations, [](const ObservationData& x, const ObservationData& y) {
        return x.keyframe == y.keyframe && x.index == y.index && x.point == y.point;
      })) {
    return ::testing::AssertionFailure() << "observations differ";
  }
  if (!same_list(a.covisibility, b.covisibility, [](const CovisibilityData& x, const CovisibilityData& y) {
        return x.keyframe == y.keyframe && x.other == y.other && x.weight == y.weight;
      })) {
    return ::testing::AssertionFailure() << "covisibility differs";
  }
  if (!same_list(a.spanning_tree, b.spanning_tree, [](const SpanningTreeData& x, const SpanningTreeData& y) {
        return x.child == y.child && x.parent == y.parent;
      })) {
    return ::testing::AssertionFailure() << "spanning trees differ";
  }
  if (!same_list(a.loop_edges, b.loop_edges, [](const LoopEdgeData& x, const LoopEdgeData& y) {
        return x.keyframe == y.keyframe && x.other == y.other;
      })) {
    return ::testing::AssertionFailure() << "loop edges differ";
  }
  if (!same_list(a.erased_keyframes, b.erased_keyframes, SameRecord)) {
    return ::testing::AssertionFailure() << "erased-keyframe records differ";
  }
  return ::testing::AssertionSuccess();
}

template <typename T>
std::vector<KeyFrameId> IdsOf(const std::vector<std::shared_ptr<T>>& entities) {
  std::vector<KeyFrameId> ids;
  for (const auto& entity : entities) ids.push_back(entity->Id());
  return ids;
}

/// Two live maps compared through their public accessors only (so a bug
/// shared by Snapshot and Build cannot hide): every field of every keyframe
/// and point, every edge, and the resolved pose of each id in `erased`.
inline ::testing::AssertionResult MapsEqual(const Map& a, const Map& b, const std::vector<KeyFrameId>& erased) {
  std::string where;  // The entity being compared.
  auto fail = [&](const std::string& what) { return ::testing::AssertionFailure() << where << what; };
  const auto keyframes_a = a.GetAllKeyFrames(), keyframes_b = b.GetAllKeyFrames();
  if (IdsOf(keyframes_a) != IdsOf(keyframes_b)) return fail("keyframe ids differ");
  const auto root_a = a.RootKeyFrame(), root_b = b.RootKeyFrame();
  if (!root_a != !root_b || (root_a && root_a->Id() != root_b->Id())) return fail("roots differ");
  for (size_t k = 0; k < keyframes_a.size(); ++k) {
    const KeyFrame& x = *keyframes_a[k];
    const KeyFrame& y = *keyframes_b[k];
    where = "keyframe " + std::to_string(x.Id().value()) + ": ";
    if (x.SourceFrameId() != y.SourceFrameId() || x.Timestamp() != y.Timestamp()) return fail("source");
    if (auto same = FeatureSetsEqual(x.Features(), y.Features()); !same) return fail(same.message());
    if (x.T_c_w().matrix() != y.T_c_w().matrix() || x.MapScale() != y.MapScale()) return fail("pose");
    if (x.R_virtual_real() != y.R_virtual_real()) return fail("R_virtual_real");
    if (x.IsProtected() != y.IsProtected() || x.IsBad() != y.IsBad()) return fail("state");
    const auto matches_x = x.GetMapPointMatches(), matches_y = y.GetMapPointMatches();
    for (size_t i = 0; i < matches_x.size(); ++i) {
      if (!matches_x[i] != !matches_y[i] || (matches_x[i] && matches_x[i]->Id() != matches_y[i]->Id())) {
        return fail("point of keypoint " + std::to_string(i));
      }
    }
    if (x.GetConnectionWeights() != y.GetConnectionWeights()) return fail("covisibility");
    const auto parent_x = x.GetParent(), parent_y = y.GetParent();
    if (!parent_x != !parent_y || (parent_x && parent_x->Id() != parent_y->Id())) return fail("parent");
    if (IdsOf(x.GetChildren()) != IdsOf(y.GetChildren())) return fail("children");
    if (IdsOf(x.GetLoopEdges()) != IdsOf(y.GetLoopEdges())) return fail("loop edges");
  }
  const auto points_a = a.GetAllMapPoints(), points_b = b.GetAllMapPoints();
  if (points_a.size() != points_b.size()) return fail("point counts differ");
  for (size_t p = 0; p < points_a.size(); ++p) {
    const MapPoint& x = *points_a[p];
    const MapPoint& y = *points_b[p];
    where = "map point " + std::to_string(x.Id().value()) + ": ";
    if (x.Id() != y.Id() || x.FirstKeyFrameId() != y.FirstKeyFrameId()) return fail("ids");
    const MapPoint::Geometry gx = x.GetGeometry(), gy = y.GetGeometry();
    if (gx.position != gy.position || gx.normal != gy.normal || gx.min_distance != gy.min_distance ||
        gx.max_distance != gy.max_distance) {
      return fail("geometry");
    }
    std::array<uint8_t, kDescriptorBytes> dx{}, dy{};
    if (x.GetDescriptor(&dx) != y.GetDescriptor(&dy) || dx != dy) return fail("descriptor");
    const auto ref_x = x.ReferenceKeyFrame(), ref_y = y.ReferenceKeyFrame();
    if (!ref_x != !ref_y || (ref_x && ref_x->Id() != ref_y->Id())) return fail("reference");
    if (x.Visible() != y.Visible() || x.Found() != y.Found()) return fail("counts");
    const auto obs_x = x.Observations(), obs_y = y.Observations();
    if (obs_x.size() != obs_y.size()) return fail("observation counts");
    for (size_t o = 0; o < obs_x.size(); ++o) {
      if (obs_x[o].first != obs_y[o].first || obs_x[o].second.index != obs_y[o].second.index) {
        return fail("observation " + std::to_string(o));
      }
    }
  }
  where.clear();
  if (a.NumErasedKeyFrames() != b.NumErasedKeyFrames()) return fail("erased counts differ");
  for (KeyFrameId id : erased) {
    const auto x = a.ResolveKeyFrame(id), y = b.ResolveKeyFrame(id);
    if (!x || !y || x->T_c_w.matrix() != y->T_c_w.matrix() || x->map_scale != y->map_scale) {
      return fail("erased keyframe " + std::to_string(id.value()) + " resolves differently");
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace fwslam::test
