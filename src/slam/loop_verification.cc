// LoopClosing's verification of a place candidate (loop_closing.h, step 2),
// on neighbourhoods: the current keyframe's window (it and its best
// covisibles) against the candidate's (it, its covisibles and their points).
//
// Pose first, then scale: at a loop most keypoints of the new keyframe have no
// map point yet (the place looks new to the current map), so point-to-point
// matches with the old place are few (7-22 on the rendered circles, where a
// Sim(3) RANSAC needs 20) while keypoint-to-point matches are several times
// more. On a jittered flight even those are few for a single keyframe, so
//  1. every window keyframe's keypoints are matched by BoW to the points of
//     the candidate and its best covisibles (the loop side), unless a pending
//     hypothesis already predicts where the window is;
//  2. cv::solvePnPRansac (EPnP) places the window keyframe with the most
//     matches (then the next, if it fails) in the loop side's world, and
//     motion-only BA refines it: the first estimate;
//  3. every window keyframe, placed by that estimate through its pose relative
//     to the seed in the current map, gets guided matches by projection of the
//     loop neighbourhood's points and its own motion-only BA, twice;
//  4. the scale (the drift between the two ends) from the depths of the points
//     both maps have at (or next to) the same keypoints, and of the loop-side
//     points that two window keyframes matched, triangulated from their poses
//     in the current map, over the whole window and a hypothesis' earlier
//     sightings; without enough of them, or with too
//     few matches in all, the place is seen but the verification is partial: a
//     confirmation of a hypothesis, never a correction;
//  5. the neighbourhood must be consistent: the window keyframe with most
//     inliers is the anchor; every other window keyframe verified on its own
//     points must sit where the anchor's pose and the current map's relative
//     pose put it (rotation and centre), else the candidate is rejected (a
//     repeated texture matches one keyframe at a wrong place, rarely a whole
//     window in the same wrong way). Each agreeing keyframe counts as a
//     confirmation of the loop.
// IsPlausibleDrift rejects loops that move the keyframe by more than drift can
// explain.

#include <algorithm>
#include <cmath>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "fwslam/geometry/pnp.h"
#include "fwslam/geometry/two_view_geometry.h"
#include "fwslam/place_recognition/bow_matcher.h"
#include "fwslam/slam/loop_closing.h"
#include "map_optimization.h"

namespace fwslam {
namespace {

/// The keyframe's points and those of its covisibles, unique and not bad.
std::vector<std::shared_ptr<MapPoint>> NeighbourhoodPoints(const std::shared_ptr<KeyFrame>& keyframe) {
  std::vector<std::shared_ptr<KeyFrame>> keyframes = keyframe->GetCovisibles();
  keyframes.insert(keyframes.begin(), keyframe);
  std::vector<std::shared_ptr<MapPoint>> points;
  std::unordered_set<MapPointId> seen;
  for (const std::shared_ptr<KeyFrame>& member : keyframes) {
    for (const std::shared_ptr<MapPoint>& point : member->GetMapPoints()) {
      if (!point->IsBad() && seen.insert(point->Id()).second) points.push_back(point);
    }
  }
  return points;
}

/// The candidate's neighbourhood points that the window's own local map does
/// not hold (the window keyframes' and their covisibles' points): a loop
/// re-observes points the current map lost track of; points the window can
/// still see through its covisibles are the recent past, seen again by
/// tracking, and matching them would take the recent past for a loop.
std::vector<std::shared_ptr<MapPoint>> LoopSidePoints(const std::shared_ptr<KeyFrame>& candidate,
                                                      const std::vector<LoopWindowMember>& members) {
  std::unordered_set<KeyFrameId> local;
  for (const LoopWindowMember& member : members) {
    local.insert(member.keyframe->Id());
    for (const std::shared_ptr<KeyFrame>& covisible : member.keyframe->GetCovisibles()) local.insert(covisible->Id());
  }
  std::unordered_set<MapPointId> held;
  std::vector<std::shared_ptr<KeyFrame>> near_keyframes;
  for (const LoopWindowMember& member : members) {
    near_keyframes.push_back(member.keyframe);
    for (const std::shared_ptr<KeyFrame>& covisible : member.keyframe->GetCovisibles()) near_keyframes.push_back(covisible);
  }
  for (const std::shared_ptr<KeyFrame>& keyframe : near_keyframes) {
    if (local.erase(keyframe->Id()) == 0) continue;  // Each once.
    for (const std::shared_ptr<MapPoint>& point : keyframe->GetMapPoints()) held.insert(point->Id());
  }
  std::vector<std::shared_ptr<MapPoint>> points = NeighbourhoodPoints(candidate);
  points.erase(std::remove_if(points.begin(), points.end(),
                              [&](const std::shared_ptr<MapPoint>& point) { return held.count(point->Id()) > 0; }),
               points.end());
  return points;
}

int CountMatches(const std::vector<std::shared_ptr<MapPoint>>& matches) {
  return static_cast<int>(std::count_if(matches.begin(), matches.end(), [](const auto& p) { return p != nullptr; }));
}

/// Per keypoint of `keyframe`, a loop-side point by BoW (null: none): the
/// candidate's and its best covisibles' points, each point used once.
std::vector<std::shared_ptr<MapPoint>> MatchToLoopSide(const KeyFrame& keyframe, const BowFeatures& bow,
                                                       const std::vector<std::shared_ptr<KeyFrame>>& loop_side,
                                                       const KeyFrameDatabase& database, double nn_ratio) {
  BowMatcherOptions options;
  options.nn_ratio = nn_ratio;
  const BowMatcher matcher(options);
  std::vector<std::shared_ptr<MapPoint>> matches(keyframe.NumFeatures());
  std::unordered_set<MapPointId> used;
  for (const std::shared_ptr<KeyFrame>& other : loop_side) {
    const std::shared_ptr<const BowFeatures> other_bow = database.GetBow(other->Id());
    if (!other_bow || other->IsBad()) continue;
    for (const BowMatch& match : matcher.SearchByBoW(*other, other_bow->features, keyframe.Features(), bow.features)) {
      if (matches[match.frame_index] || !match.point || match.point->IsBad()) continue;
      if (!used.insert(match.point->Id()).second) continue;
      matches[match.frame_index] = match.point;
    }
  }
  return matches;
}

/// EPnP in RANSAC on the matches; keeps only the inliers. False if too few.
bool EstimatePosePnP(const KeyFrame& keyframe, const LoopClosingOptions& options,
                     std::vector<std::shared_ptr<MapPoint>>* matches, SE3* T_c_w) {
  std::vector<cv::Point3d> object_points;
  std::vector<cv::Point2d> image_points;
  std::vector<size_t> indices;
  for (size_t i = 0; i < matches->size(); ++i) {
    if (!(*matches)[i]) continue;
    const Vec3 p_w = (*matches)[i]->Position();
    const cv::KeyPoint& kp = keyframe.UndistortedKeypoint(i);
    object_points.emplace_back(p_w.x(), p_w.y(), p_w.z());
    image_points.emplace_back(kp.pt.x, kp.pt.y);
    indices.push_back(i);
  }
  // Level-0 bound: the whitened chi-square bound at sigma = 1 px.
  PnPRansacOptions pnp;
  pnp.iterations = options.ransac_iterations;
  pnp.reprojection_px = static_cast<float>(std::sqrt(options.chi2_threshold));
  const PnPRansacResult result = SolvePnPRansac(object_points, image_points, keyframe.Intrinsics(), pnp);
  if (!result.found || static_cast<int>(result.inliers.size()) < options.min_pnp_inliers) return false;
  *T_c_w = result.T_c_w;
  std::vector<std::shared_ptr<MapPoint>> kept(matches->size());
  for (const int k : result.inliers) kept[indices[static_cast<size_t>(k)]] = (*matches)[indices[static_cast<size_t>(k)]];
  *matches = std::move(kept);
  return true;
}

/// Where `member` is in the loop side's world if `anchor` is at T_anchor_loop:
/// their relative pose in the current map, its translation divided by the
/// loop's scale (current-map units per loop-side unit).
SE3 PosePredictedFrom(const KeyFrame& member, const KeyFrame& anchor, const SE3& T_anchor_loop, double scale) {
  SE3 T_member_anchor = member.T_c_w() * anchor.T_w_c();
  T_member_anchor.translation() /= scale;
  return T_member_anchor * T_anchor_loop;
}

/// Least parallax, degrees, of a triangulated scale pair: one pixel of noise
/// at a few hundred pixels of focal length is ~0.1 degree, so the depth of a
/// single pair is within ~10 %; the median of many is much better (on the
/// jittered test circle their median is within 3 % of the own points').
constexpr double kMinScalePairParallaxDeg = 1.0;

/// Scale pairs that need no point of the current map: a loop-side point that
/// two verified window keyframes matched is triangulated from their poses in
/// the current map (the pair with the widest parallax); its depth there over
/// its depth in the loop side's world is the scale. The first keyframes back
/// over a place have few points of their own on the old ground, but all of
/// them see it.
void AddTriangulatedRatios(const std::vector<LoopWindowMember>& window,
                           const std::vector<LoopWindowMember>& earlier_sightings, std::vector<double>* ratios) {
  // The window's keyframes, then the earlier sightings' (their points counted
  // only if the window saw them too: the others are in the earlier ratios).
  std::vector<const LoopWindowMember*> members;
  std::unordered_set<KeyFrameId> in_window;
  for (const LoopWindowMember& member : window) {
    if (member.inliers == 0) continue;
    members.push_back(&member);
    in_window.insert(member.keyframe->Id());
  }
  const size_t window_count = members.size();
  for (const LoopWindowMember& member : earlier_sightings) {
    if (!member.keyframe->IsBad() && in_window.count(member.keyframe->Id()) == 0) members.push_back(&member);
  }
  std::unordered_map<MapPointId, std::vector<std::pair<size_t, size_t>>> sightings;  // Point: (member, keypoint).
  for (size_t m = 0; m < members.size(); ++m) {
    for (size_t i = 0; i < members[m]->matches.size(); ++i) {
      const std::shared_ptr<MapPoint>& point = members[m]->matches[i];
      if (!point) continue;
      auto found = sightings.find(point->Id());
      if (m >= window_count && found == sightings.end()) continue;
      if (found == sightings.end()) found = sightings.emplace(point->Id(), std::vector<std::pair<size_t, size_t>>{}).first;
      found->second.push_back({m, i});
    }
  }
  const double max_cos = std::cos(kMinScalePairParallaxDeg * 3.14159265358979323846 / 180.0);
  for (const auto& [id, seen] : sightings) {
    if (seen.size() < 2) continue;
    // The widest parallax among the sightings' rays (current-map poses).
    double best_cos = max_cos;
    std::optional<std::pair<size_t, size_t>> pair;
    std::vector<Vec3> rays;
    for (const auto& [m, i] : seen) {
      const KeyFrame& keyframe = *members[m]->keyframe;
      const cv::Point2f& pt = keyframe.UndistortedKeypoint(i).pt;
      rays.push_back((keyframe.T_w_c().rotation() * keyframe.Intrinsics().Unproject(Vec2(pt.x, pt.y))).normalized());
    }
    // Sightings are in member order, the window's first: a pair needs one of them.
    for (size_t a = 0; a < seen.size() && seen[a].first < window_count; ++a) {
      for (size_t b = a + 1; b < seen.size(); ++b) {
        const double c = rays[a].dot(rays[b]);
        if (c < best_cos) {
          best_cos = c;
          pair = std::make_pair(a, b);
        }
      }
    }
    if (!pair) continue;
    const auto [ma, ia] = seen[pair->first];
    const auto [mb, ib] = seen[pair->second];
    const KeyFrame& ka = *members[ma]->keyframe;
    const KeyFrame& kb = *members[mb]->keyframe;
    const SE3 Ta = ka.T_c_w();
    const SE3 Tb = kb.T_c_w();
    const Eigen::Matrix<double, 3, 4> Pa = ProjectionMatrix(ka.Intrinsics(), Ta);
    const Eigen::Matrix<double, 3, 4> Pb = ProjectionMatrix(kb.Intrinsics(), Tb);
    const cv::KeyPoint& kpa = ka.UndistortedKeypoint(ia);
    const cv::KeyPoint& kpb = kb.UndistortedKeypoint(ib);
    const Vec2 xa(kpa.pt.x, kpa.pt.y);
    const Vec2 xb(kpb.pt.x, kpb.pt.y);
    Vec3 p_w;
    if (!TriangulateDLT(Pa, Pb, xa, xb, &p_w) || !p_w.allFinite()) continue;
    const Vec3 pa = Ta * p_w;
    const Vec3 pb = Tb * p_w;
    if (!(pa.z() > 0 && pb.z() > 0)) continue;
    // A wrong match (or a keyframe moved since) does not reproject.
    constexpr double kChi2TwoDof95 = 5.991;
    if ((ka.Intrinsics().Project(pa) - xa).squaredNorm() * ka.Pyramid().InvSigma2(kpa.octave) > kChi2TwoDof95 ||
        (kb.Intrinsics().Project(pb) - xb).squaredNorm() * kb.Pyramid().InvSigma2(kpb.octave) > kChi2TwoDof95)
      continue;
    const double depth_loop = (members[ma]->T_loop * members[ma]->matches[ia]->Position()).z();
    if (depth_loop > 0) ratios->push_back(pa.z() / depth_loop);
  }
}

/// The scale pairs of a window: per verified loop-side match, the depth in
/// the current map of the window keyframe's own point at that keypoint, or
/// else at the nearest keypoint with a point within `radius_px` (the first
/// keyframe back over a place has few points of its own there, but the ground
/// next to a matched keypoint is at nearly its depth), over the loop-side
/// point's depth. Independent of the scale assumed for placing the window
/// (each depth under its member's own pose).
std::vector<double> ScaleRatios(const std::vector<LoopWindowMember>& members,
                                const std::vector<LoopWindowMember>& earlier_sightings, double radius_px) {
  std::vector<double> ratios;
  for (const LoopWindowMember& member : members) {
    if (member.inliers == 0) continue;
    const KeyFrame& keyframe = *member.keyframe;
    const SE3 T_c_w = keyframe.T_c_w();
    std::vector<std::pair<cv::Point2f, double>> own_depths;  // Keypoint, depth of its own point.
    std::vector<double> depth_at(member.matches.size(), 0.0);
    for (size_t i = 0; i < member.matches.size(); ++i) {
      const std::shared_ptr<MapPoint> own = keyframe.GetMapPoint(i);
      if (!own || own->IsBad() || own == member.matches[i]) continue;
      const double z = (T_c_w * own->Position()).z();
      if (z <= 0) continue;
      depth_at[i] = z;
      own_depths.emplace_back(keyframe.UndistortedKeypoint(i).pt, z);
    }
    for (size_t i = 0; i < member.matches.size(); ++i) {
      const std::shared_ptr<MapPoint>& loop_point = member.matches[i];
      if (!loop_point) continue;
      const double depth_loop = (member.T_loop * loop_point->Position()).z();
      if (depth_loop <= 0) continue;
      double depth_own = depth_at[i];
      if (depth_own <= 0) {
        const cv::Point2f& at = keyframe.UndistortedKeypoint(i).pt;
        double best = radius_px * radius_px;
        for (const auto& [pt, z] : own_depths) {
          const double d2 = (pt.x - at.x) * (pt.x - at.x) + (pt.y - at.y) * (pt.y - at.y);
          if (d2 <= best) {
            best = d2;
            depth_own = z;
          }
        }
      }
      if (depth_own > 0) ratios.push_back(depth_own / depth_loop);
    }
  }
  AddTriangulatedRatios(members, earlier_sightings, &ratios);
  return ratios;
}

/// The scale of the loop (the drift between its two ends): the median ratio,
/// which ignores the young points of the current side triangulated wrong.
std::optional<double> LoopScale(std::vector<double> ratios, int min_pairs) {
  if (static_cast<int>(ratios.size()) < min_pairs) return std::nullopt;
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2), ratios.end());
  return ratios[ratios.size() / 2];
}

/// Median depth of a member's matched loop-side points under its loop pose.
double MedianMatchDepth(const LoopWindowMember& member) {
  std::vector<double> depths;
  for (const std::shared_ptr<MapPoint>& point : member.matches) {
    if (!point) continue;
    const double z = (member.T_loop * point->Position()).z();
    if (z > 0) depths.push_back(z);
  }
  if (depths.empty()) return 0.0;
  std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2), depths.end());
  return depths[depths.size() / 2];
}

double RotationAngleDeg(const Mat3& R) {
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  return std::acos(c) * 180.0 / 3.14159265358979323846;
}

}  // namespace

void LoopScaleEvidence::Add(const LoopScaleEvidence& other) {
  ratios.insert(ratios.end(), other.ratios.begin(), other.ratios.end());
  sightings.insert(sightings.end(), other.sightings.begin(), other.sightings.end());
  if (sightings.size() > kMaxSightings)
    sightings.erase(sightings.begin(), sightings.end() - static_cast<std::ptrdiff_t>(kMaxSightings));
}

bool LoopClosing::Verify(const Map& map, const std::shared_ptr<KeyFrame>& keyframe,
                         const std::shared_ptr<KeyFrame>& candidate, const std::optional<SE3>& predicted,
                         const LoopScaleEvidence& earlier, Verified* out) {
  if (candidate->IsBad()) return false;
  // The window: the keyframe first, then its best covisibles.
  std::vector<LoopWindowMember> members;
  std::vector<std::shared_ptr<KeyFrame>> window = keyframe->GetBestCovisibles(options_.covisible_checks);
  window.insert(window.begin(), keyframe);
  for (const std::shared_ptr<KeyFrame>& member : window) {
    if (!member->IsBad() && database_->GetBow(member->Id())) members.push_back({member, {}, SE3::Identity(), 0});
  }
  if (members.empty() || members.front().keyframe != keyframe) return false;
  for (LoopWindowMember& member : members) member.matches.resize(member.keyframe->NumFeatures());

  // 1-2. First estimates, tried in turn: a pending hypothesis' prediction;
  // the window keyframes placed by PnP on their BoW matches, best-matched
  // first; the map's own pose of the keyframe (same map: the loop side is
  // off by the drift alone), searched within the pixels that drift can move
  // a point (prior_drift_ratio of the path since the loop keyframe, at the
  // scene's median depth; a candidate of another map has no such pose).
  struct Seed {
    size_t member;
    SE3 T_loop;
    std::vector<std::shared_ptr<MapPoint>> matches;
    double first_radius_factor;
  };
  std::vector<Seed> seeds;
  if (predicted) seeds.push_back({0, *predicted, {}, options_.search_radius_factor});
  PoseOptimizationOptions pose_options;
  pose_options.min_inliers = options_.min_member_inliers;
  PoseOptimizationOptions seed_options;
  seed_options.min_inliers = options_.min_pnp_inliers;
  if (!predicted) {
    std::vector<std::shared_ptr<KeyFrame>> loop_side = candidate->GetBestCovisibles(options_.verify_covisibles);
    loop_side.insert(loop_side.begin(), candidate);
    std::vector<std::pair<int, size_t>> order;
    std::vector<std::vector<std::shared_ptr<MapPoint>>> bow_matches(members.size());
    for (size_t m = 0; m < members.size(); ++m) {
      const std::shared_ptr<const BowFeatures> bow = database_->GetBow(members[m].keyframe->Id());
      bow_matches[m] = MatchToLoopSide(*members[m].keyframe, *bow, loop_side, *database_, options_.bow_nn_ratio);
      order.push_back({CountMatches(bow_matches[m]), m});
    }
    std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& [count, m] : order) {
      if (count < options_.min_bow_matches) break;
      std::vector<std::shared_ptr<MapPoint>> matches = bow_matches[m];
      SE3 T = SE3::Identity();
      if (!EstimatePosePnP(*members[m].keyframe, options_, &matches, &T)) continue;
      if (OptimizeKeyFramePose(*members[m].keyframe, &T, &matches, seed_options) < options_.min_pnp_inliers) continue;
      seeds.push_back({m, T, std::move(matches), options_.search_radius_factor});
    }
    const double depth = keyframe->SceneDepthQuantile(0.5);
    if (options_.prior_drift_ratio > 0 && depth > 0 && map.HasKeyFrame(candidate->Id())) {
      const double drift_px = keyframe->Intrinsics().fx * options_.prior_drift_ratio *
                              PathSinceLoop(map, *keyframe, *candidate) / depth;
      seeds.push_back({0, keyframe->T_c_w(), {}, std::max(options_.search_radius_factor, drift_px)});
    }
  }

  // 3. Every window keyframe from the first estimate: guided matching of the
  // loop neighbourhood's points and motion-only BA, twice (the second search,
  // under the refined pose and the normal radius, finds what the first missed).
  const std::vector<std::shared_ptr<MapPoint>> loop_points = LoopSidePoints(candidate, members);
  std::optional<Verified> best;
  for (const Seed& seed : seeds) {
    const KeyFrame& seed_keyframe = *members[seed.member].keyframe;
    // The seed's own keyframe first: if it is not verified, the others,
    // placed from it, are not tried.
    std::vector<size_t> order{seed.member};
    for (size_t m = 0; m < members.size(); ++m) {
      if (m != seed.member) order.push_back(m);
    }
    for (LoopWindowMember& member : members) member.inliers = 0;
    for (const size_t m : order) {
      if (m != seed.member && members[seed.member].inliers == 0) break;
      LoopWindowMember& member = members[m];
      SE3 T = m == seed.member ? seed.T_loop : PosePredictedFrom(*member.keyframe, seed_keyframe, seed.T_loop, 1.0);
      if (m == seed.member && !seed.matches.empty()) {
        member.matches = seed.matches;
      } else {
        std::fill(member.matches.begin(), member.matches.end(), nullptr);
      }
      int inliers = 0;
      for (int pass = 0; pass < 2; ++pass) {
        const double radius = pass == 0 ? seed.first_radius_factor : options_.search_radius_factor;
        matcher_.SearchByProjection(*member.keyframe, T, loop_points, radius, &member.matches,
                                    /*tracking_thresholds=*/true);
        // A search wider than the normal radius (from the map's own pose)
        // takes wrong look-alikes too: RANSAC picks the pose first.
        if (pass == 0 && radius > options_.search_radius_factor) {
          std::vector<std::shared_ptr<MapPoint>> kept = member.matches;
          SE3 T_pnp = T;
          if (EstimatePosePnP(*member.keyframe, options_, &kept, &T_pnp)) {
            member.matches = std::move(kept);
            T = T_pnp;
          }
        }
        inliers = OptimizeKeyFramePose(*member.keyframe, &T, &member.matches, pose_options);
        if (inliers < options_.min_member_inliers) break;
      }
      if (inliers < options_.min_member_inliers) {
        std::fill(member.matches.begin(), member.matches.end(), nullptr);
        inliers = 0;
      }
      member.inliers = inliers;
      member.T_loop = T;
    }
    Verified trial;
    if (!AcceptWindow(keyframe, candidate, members, loop_points, earlier, &trial)) continue;
    // A complete verification from a later seed is worth more than a partial one.
    if (trial.complete || !best || trial.num_matches > best->num_matches) best = std::move(trial);
    if (best->complete) break;
  }
  if (!best) return false;
  *out = std::move(*best);
  return true;
}

bool LoopClosing::AcceptWindow(const std::shared_ptr<KeyFrame>& keyframe, const std::shared_ptr<KeyFrame>& candidate,
                               std::vector<LoopWindowMember>& members,
                               const std::vector<std::shared_ptr<MapPoint>>& loop_points,
                               const LoopScaleEvidence& earlier, Verified* out) const {
  // The anchor: the window keyframe verified on most points.
  size_t anchor = 0;
  for (size_t m = 1; m < members.size(); ++m) {
    if (members[m].inliers > members[anchor].inliers) anchor = m;
  }
  if (members[anchor].inliers < options_.min_pnp_inliers) return false;

  // 4. The scale over the window and the hypothesis' earlier sightings
  // (unknown: 1 for placing the window, and the verification is partial).
  const ImageBounds& bounds = keyframe->Features().Bounds();
  const double radius_px = options_.scale_pair_radius * (bounds.max_x - bounds.min_x);
  std::vector<double> ratios = ScaleRatios(members, earlier.sightings, radius_px);
  std::vector<double> pooled = earlier.ratios;
  pooled.insert(pooled.end(), ratios.begin(), ratios.end());
  const std::optional<double> known_scale = LoopScale(std::move(pooled), options_.min_scale_pairs);
  const double scale = known_scale.value_or(1.0);

  // 5. Consistency of the neighbourhood: the other verified window keyframes
  // where the anchor puts them. One verified on covisible_min_matches points of
  // its own that sits elsewhere rejects the loop; each that agrees confirms
  // it; weaker ones add their inliers only if they agree.
  const LoopWindowMember& anchor_member = members[anchor];
  int agreeing = 0;
  int total = anchor_member.inliers;
  for (size_t m = 0; m < members.size(); ++m) {
    const LoopWindowMember& member = members[m];
    if (m == anchor || member.inliers == 0) continue;
    const SE3 T_expected = PosePredictedFrom(*member.keyframe, *anchor_member.keyframe, anchor_member.T_loop, scale);
    const double rotation_deg = RotationAngleDeg((member.T_loop * T_expected.inverse()).rotation());
    const double shift = (member.T_loop.inverse().translation() - T_expected.inverse().translation()).norm();
    const bool agrees = rotation_deg <= options_.window_max_rotation_deg &&
                        shift <= options_.window_max_shift_ratio * MedianMatchDepth(member);
    const bool strong = member.inliers >= options_.covisible_min_matches;
    if (strong && !agrees) return false;  // Two keyframes of one neighbourhood see the loop side in different places.
    if (!agrees) continue;
    total += member.inliers;
    if (strong) ++agreeing;
  }
  const bool complete = known_scale && total >= options_.min_total_matches;
  if (!complete && anchor_member.inliers < options_.covisible_min_matches) return false;

  // The current keyframe in the loop side's world, scaled to the current map's
  // units (x_current = s (R x_loop_world + t); Sim3::ToSE3 gives the SE3 pose back).
  const SE3 T_loop = anchor == 0 ? anchor_member.T_loop
                                 : PosePredictedFrom(*keyframe, *anchor_member.keyframe, anchor_member.T_loop, scale);
  out->loop = candidate;
  out->S_c_w = Sim3(T_loop.rotation(), scale * T_loop.translation(), scale);
  out->scale = scale;
  out->complete = complete;
  out->matches = members.front().matches;
  out->loop_points = loop_points;
  out->num_matches = total;
  out->agreeing = agreeing;
  out->scale_evidence.ratios = std::move(ratios);
  for (const LoopWindowMember& member : members) {
    if (member.inliers > 0) out->scale_evidence.sightings.push_back(member);
  }
  return true;
}

double LoopClosing::PathSinceLoop(const Map& map, const KeyFrame& keyframe, const KeyFrame& loop) {
  // Keyframe centres in creation order from the loop keyframe on.
  double path = 0.0;
  std::optional<Vec3> previous;
  for (const std::shared_ptr<KeyFrame>& other : map.GetAllKeyFrames()) {
    if (other->IsBad() || other->Id() < loop.Id() || other->Id() > keyframe.Id()) continue;
    const Vec3 centre = other->T_w_c().translation();
    if (previous) path += (centre - *previous).norm();
    previous = centre;
  }
  return path;
}

bool LoopClosing::IsPlausibleDrift(const Map& map, const KeyFrame& keyframe, const Verified& loop) const {
  const double path = PathSinceLoop(map, keyframe, *loop.loop);
  const Vec3 before = keyframe.T_w_c().translation();
  const Vec3 after = loop.S_c_w.ToSE3().inverse().translation();
  const double jump = (after - before).norm();
  return jump <= options_.max_drift_ratio * path;
}

}  // namespace fwslam
