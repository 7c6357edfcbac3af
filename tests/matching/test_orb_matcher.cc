#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "fwslam/core/error.h"
#include "fwslam/map/atlas.h"
#include "fwslam/matching/orb_matcher.h"
#include "synthetic_scene.h"

namespace fwslam {
namespace {

using test::SceneView;

/// Match statistics. A look-alike match pairs a point with the repeated-texture
/// keypoint 2 px from its true one (the scene's confuser): wrong keypoint, but
/// nearly the right place. Anything else that is not a true positive is wrong.
struct Score {
  int true_positives = 0;
  int lookalikes = 0;
  int matched = 0;
  int expected = 0;
  double Precision() const { return matched ? static_cast<double>(true_positives) / matched : 1.0; }
  /// Fraction of matches that are neither true nor look-alikes.
  double WrongRate() const {
    return matched ? static_cast<double>(matched - true_positives - lookalikes) / matched : 0.0;
  }
  double Recall() const { return expected ? static_cast<double>(true_positives) / expected : 1.0; }
  void Count(int true_point, int matched_point, int matched_source) {
    ++matched;
    if (true_point >= 0 && matched_point == true_point) {
      ++true_positives;
    } else if (true_point >= 0 && matched_source == true_point) {
      ++lookalikes;
    }
  }
  void Print(const char* what) const {
    std::printf("[ score    ] %s: precision %.4f recall %.4f wrong %.4f (%d true, %d look-alike of %d matched; "
                "%d expected)\n",
                what, Precision(), Recall(), WrongRate(), true_positives, lookalikes, matched, expected);
  }
};

/// Two keyframes observing a random scene, with one map point per scene point
/// seen by both (descriptor, normal and distance range computed).
class MatcherFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = test::MakeScene(rng_, options_);
    for (const Vec3& center : {Vec3(0, 0, 0), Vec3(0.3, 0.05, 0)}) {
      const SE3 T_c_w = test::CameraPose(center, Vec3(0, 0.02, 0));
      views_.push_back(test::RenderView(scene_, T_c_w, rng_, options_));
      keyframes_.push_back(map_->CreateKeyFrame(test::ViewFrame(views_.size(), views_.back(), T_c_w)));
    }
    point_of_scene_.assign(scene_.size(), nullptr);
    for (size_t s = 0; s < scene_.size(); ++s) {
      const int k0 = views_[0].keypoint_of_point[s], k1 = views_[1].keypoint_of_point[s];
      if (k0 < 0 || k1 < 0) continue;
      auto point = map_->CreateMapPoint(scene_[s].position, keyframes_[0]);
      map_->AddObservation(keyframes_[0], static_cast<size_t>(k0), point);
      map_->AddObservation(keyframes_[1], static_cast<size_t>(k1), point);
      point->ComputeDistinctiveDescriptor();
      point->UpdateNormalAndDepth();
      point_of_scene_[s] = point;
      scene_of_point_[point.get()] = s;
      points_.push_back(point);
    }
    ASSERT_GT(points_.size(), 300u);
  }

  std::mt19937 rng_{2024};
  test::SceneOptions options_;
  std::vector<test::ScenePoint> scene_;
  std::vector<SceneView> views_;
  Atlas atlas_;
  std::shared_ptr<Map> map_ = atlas_.ActiveMap();
  std::vector<std::shared_ptr<KeyFrame>> keyframes_;
  std::vector<std::shared_ptr<MapPoint>> points_;
  std::vector<std::shared_ptr<MapPoint>> point_of_scene_;
  std::map<const MapPoint*, size_t> scene_of_point_;
  ORBmatcher matcher_;
};

TEST_F(MatcherFixture, LocalMapSearchIsPreciseCompleteAndLevelAware) {
  const SE3 T_c_w = test::CameraPose(Vec3(0.7, 0.1, 0.3), Vec3(0.01, -0.03, 0.02));
  SceneView view = test::RenderView(scene_, T_c_w, rng_, options_);
  // Every 8th visible point is re-detected at a level 3 away from the true one
  // with its exact descriptor: the search must not take it.
  std::vector<int> wrong_level_keypoints;
  int visible = 0;
  for (size_t s = 0; s < scene_.size(); ++s) {
    const int k = view.keypoint_of_point[s];
    if (k < 0 || !point_of_scene_[s]) continue;
    if (visible++ % 8 != 0) continue;
    cv::KeyPoint& kp = view.keypoints[static_cast<size_t>(k)];
    kp.octave = kp.octave + 3 <= 7 ? kp.octave + 3 : kp.octave - 3;
    if (kp.octave < 0) continue;
    view.descriptors[static_cast<size_t>(k)] = scene_[s].descriptor.clone();
    wrong_level_keypoints.push_back(k);
  }
  ASSERT_GT(wrong_level_keypoints.size(), 30u);
  Frame frame = test::ViewFrame(10, view, T_c_w);
  const LocalMapSearchResult result = matcher_.SearchByProjection(frame, points_, 1.0);

  auto is_wrong_level = [&](int k) {
    return std::find(wrong_level_keypoints.begin(), wrong_level_keypoints.end(), k) != wrong_level_keypoints.end();
  };
  // Scored over points whose true keypoint is available; a point whose true
  // keypoint sits at a wrong level can only find its look-alike (reported).
  Score score;
  for (size_t s = 0; s < scene_.size(); ++s) {
    const int k = view.keypoint_of_point[s];
    if (point_of_scene_[s] && k >= 0 && !is_wrong_level(k)) ++score.expected;
  }
  int lookalike_matches = 0;
  for (size_t i = 0; i < frame.NumFeatures(); ++i) {
    const auto& point = frame.GetMapPoint(i);
    if (!point) continue;
    const size_t s = scene_of_point_.at(point.get());
    if (is_wrong_level(view.keypoint_of_point[s])) {
      EXPECT_EQ(view.source_point_of_keypoint[i], static_cast<int>(s));  // Its look-alike, nothing else.
      ++lookalike_matches;
      continue;
    }
    score.Count(static_cast<int>(s), view.point_of_keypoint[i], view.source_point_of_keypoint[i]);
  }
  std::printf("[ score    ] points at a wrong level that took their look-alike: %d of %zu\n", lookalike_matches,
              wrong_level_keypoints.size());
  score.Print("local map");
  EXPECT_EQ(result.matched, score.matched + lookalike_matches);
  EXPECT_LE(score.WrongRate(), 0.002);
  EXPECT_GE(score.Precision(), 0.99);
  EXPECT_GE(score.Recall(), 0.975);
  for (int k : wrong_level_keypoints) EXPECT_EQ(frame.GetMapPoint(static_cast<size_t>(k)), nullptr);
  EXPECT_GE(result.visible.size(), static_cast<size_t>(score.expected));

  // A second search adds nothing: matched points and taken keypoints are skipped.
  EXPECT_EQ(matcher_.SearchByProjection(frame, points_, 1.0).matched, 0);
}

TEST_F(MatcherFixture, LocalMapVisibilityTest) {
  const auto& point = points_.front();
  const SE3 T_c_w = keyframes_[0]->T_c_w();
  const std::optional<ProjectedPoint> seen = matcher_.ProjectIfVisible(keyframes_[0]->Features(), T_c_w, *point);
  ASSERT_TRUE(seen.has_value());
  EXPECT_NEAR(seen->distance, (point->Position() - keyframes_[0]->CameraCenter()).norm(), 1e-9);
  // Behind the camera: turned around 180 degrees about y.
  EXPECT_FALSE(matcher_.ProjectIfVisible(keyframes_[0]->Features(),
                                         MakeSE3(Quat(Eigen::AngleAxisd(M_PI, Vec3::UnitY())), Vec3::Zero()) * T_c_w,
                                         *point));
  // Too far: 3x the point's maximum distance along its viewing ray.
  const Vec3 ray = point->Position() - keyframes_[0]->CameraCenter();
  const SE3 far = test::CameraPose(point->Position() - ray.normalized() * 3 * point->MaxDistance());
  EXPECT_FALSE(matcher_.ProjectIfVisible(keyframes_[0]->Features(), far, *point));
  // Viewing angle above 60 degrees: seen from the side.
  const Vec3 side = point->Position() + Vec3(-8, 0, -1);
  const SE3 oblique = test::CameraPose(side, Vec3(0, std::atan2(8, 1), 0));
  ASSERT_GT((oblique * point->Position()).z(), 0);
  EXPECT_FALSE(matcher_.ProjectIfVisible(keyframes_[0]->Features(), oblique, *point));
}

TEST_F(MatcherFixture, MotionModelSearchKeepsTheDominantRotation) {
  // Last frame: the second keyframe's view, with its true associations.
  Frame last = test::ViewFrame(20, views_[1], keyframes_[1]->T_c_w());
  for (size_t s = 0; s < scene_.size(); ++s) {
    if (point_of_scene_[s]) last.SetMapPoint(static_cast<size_t>(views_[1].keypoint_of_point[s]), point_of_scene_[s]);
  }
  const SE3 T_true = test::CameraPose(Vec3(0.5, 0.1, 0.2), Vec3(0, 0.03, 0));
  // The image rolled 25 degrees: all true matches agree on the angle change.
  SceneView view = test::RenderView(scene_, T_true, rng_, options_, 25.f);
  std::uniform_real_distribution<float> any_angle(0, 360);
  std::vector<int> scrambled;
  int n = 0;
  for (size_t s = 0; s < scene_.size(); ++s) {
    const int k = view.keypoint_of_point[s];
    if (k < 0 || !point_of_scene_[s] || n++ % 10 != 0) continue;
    view.keypoints[static_cast<size_t>(k)].angle = any_angle(rng_);
    scrambled.push_back(k);
  }
  // Predicted pose: 3 cm and 0.3 degrees off.
  const SE3 T_predicted = MakeSE3(Quat(Eigen::AngleAxisd(0.3 * M_PI / 180, Vec3::UnitX())), Vec3(0.03, 0, 0)) * T_true;

  for (bool check_orientation : {true, false}) {
    ORBmatcherOptions options;
    options.check_orientation = check_orientation;
    Frame current = test::ViewFrame(21, view, T_predicted);
    const int matched = ORBmatcher(options).SearchByProjection(current, last, 15.0);
    Score score;
    int scrambled_kept = 0;
    for (size_t s = 0; s < scene_.size(); ++s) {
      const int k = view.keypoint_of_point[s];
      if (point_of_scene_[s] && k >= 0 && views_[1].keypoint_of_point[s] >= 0 &&
          std::find(scrambled.begin(), scrambled.end(), k) == scrambled.end()) {
        ++score.expected;
      }
    }
    for (size_t i = 0; i < current.NumFeatures(); ++i) {
      const auto& point = current.GetMapPoint(i);
      if (!point) continue;
      if (std::find(scrambled.begin(), scrambled.end(), static_cast<int>(i)) != scrambled.end()) {
        ++scrambled_kept;
        continue;
      }
      score.Count(static_cast<int>(scene_of_point_.at(point.get())), view.point_of_keypoint[i],
                  view.source_point_of_keypoint[i]);
    }
    EXPECT_EQ(matched, score.matched + scrambled_kept);
    if (check_orientation) {
      score.Print("motion model");
      std::printf("[ score    ] scrambled-angle matches kept: %d of %zu\n", scrambled_kept, scrambled.size());
      EXPECT_LE(score.WrongRate(), 0.002);
      EXPECT_GE(score.Precision(), 0.99);
      EXPECT_GE(score.Recall(), 0.98);
      EXPECT_LE(scrambled_kept, static_cast<int>(0.15 * static_cast<double>(scrambled.size())));
    } else {
      EXPECT_GE(scrambled_kept, static_cast<int>(0.9 * static_cast<double>(scrambled.size())));
    }
  }
}

TEST_F(MatcherFixture, FuseMergesDuplicatesAndAddsObservations) {
  std::vector<std::shared_ptr<KeyFrame>> later;
  std::vector<SceneView> later_views;
  for (const Vec3& center : {Vec3(0.6, 0.1, 0.1), Vec3(0.9, 0.1, 0.2)}) {
    const SE3 T_c_w = test::CameraPose(center, Vec3(0, 0.04, 0));
    later_views.push_back(test::RenderView(scene_, T_c_w, rng_, options_));
    later.push_back(map_->CreateKeyFrame(test::ViewFrame(30 + later.size(), later_views.back(), T_c_w)));
  }
  // Every other point seen by both later keyframes also has a duplicate there,
  // as if triangulated again from them.
  std::normal_distribution<double> offset(0, 0.01);
  std::vector<std::weak_ptr<MapPoint>> duplicates;
  size_t expected_points = points_.size();
  for (size_t s = 0; s < scene_.size(); ++s) {
    const int k2 = later_views[0].keypoint_of_point[s], k3 = later_views[1].keypoint_of_point[s];
    if (!point_of_scene_[s] || k2 < 0 || k3 < 0 || s % 2 != 0) continue;
    auto duplicate = map_->CreateMapPoint(scene_[s].position + Vec3(offset(rng_), offset(rng_), offset(rng_)), later[0]);
    map_->AddObservation(later[0], static_cast<size_t>(k2), duplicate);
    map_->AddObservation(later[1], static_cast<size_t>(k3), duplicate);
    duplicate->ComputeDistinctiveDescriptor();
    duplicate->UpdateNormalAndDepth();
    duplicates.push_back(duplicate);
  }
  ASSERT_GT(duplicates.size(), 100u);
  ASSERT_EQ(map_->NumMapPoints(), expected_points + duplicates.size());

  const int fused = matcher_.Fuse(*map_, later[0], points_, 3.0);
  Score score;
  for (size_t s = 0; s < scene_.size(); ++s) {
    if (point_of_scene_[s] && later_views[0].keypoint_of_point[s] >= 0) ++score.expected;
  }
  for (size_t i = 0; i < later[0]->NumFeatures(); ++i) {
    const auto point = later[0]->GetMapPoint(i);
    if (!point || !scene_of_point_.count(point.get())) continue;  // None, or an unfused duplicate.
    score.Count(static_cast<int>(scene_of_point_.at(point.get())), later_views[0].point_of_keypoint[i],
                later_views[0].source_point_of_keypoint[i]);
  }
  score.Print("fuse");
  EXPECT_EQ(fused, score.matched);
  // The 95 % chi-square reprojection gate against 1-px keypoint noise keeps
  // 95 % of the true keypoints in expectation: recall is bounded near that.
  EXPECT_LE(score.WrongRate(), 0.002);
  EXPECT_GE(score.Precision(), 0.98);
  EXPECT_GE(score.Recall(), 0.93);
  size_t freed = 0;
  for (const auto& weak : duplicates) freed += weak.expired() ? 1 : 0;
  std::printf("[ score    ] duplicates freed: %zu of %zu\n", freed, duplicates.size());
  EXPECT_GE(static_cast<double>(freed), 0.92 * static_cast<double>(duplicates.size()));
  EXPECT_EQ(map_->NumMapPoints(), expected_points + duplicates.size() - freed);
  // A merged point carries all four observations.
  for (size_t s = 0; s < scene_.size(); ++s) {
    const auto& point = point_of_scene_[s];
    if (point && point->IsObservedBy(later[1]->Id())) {
      EXPECT_EQ(point->NumObservations(), 4u);
      EXPECT_EQ(static_cast<int>(*point->IndexIn(later[1]->Id())), later_views[1].keypoint_of_point[s]);
    }
  }
}

TEST(FuseRule, TheBetterObservedPointSurvives) {
  // One 3D point triangulated twice: E (seen by kf1, kf2, kf3) and P (seen by
  // kf0 and kf3 at a second keypoint). Fusing P into kf1, where E sits, keeps E.
  std::mt19937 rng(12);
  const Vec3 X(0.2, -0.1, 6.0);
  const cv::Mat descriptor = test::RandomDescriptor(rng);
  Atlas atlas;
  const auto map = atlas.ActiveMap();
  std::vector<std::shared_ptr<KeyFrame>> kfs;
  for (int k = 0; k < 4; ++k) {
    const SE3 T_c_w = test::CameraPose(Vec3(0.2 * k, 0, 0));
    const Vec2 px = test::TestIntrinsics().Project(T_c_w * X);
    // Keypoint 0 at the projection; keypoint 1 a weaker look-alike 1 px away.
    kfs.push_back(map->CreateKeyFrame(test::MakeFrame(
        static_cast<uint64_t>(k), {test::MakeKeypoint(px.x(), px.y(), 0), test::MakeKeypoint(px.x() + 1, px.y(), 0)},
        {test::FlipBits(descriptor, 3, rng), test::FlipBits(descriptor, 20, rng)}, T_c_w)));
  }
  auto e = map->CreateMapPoint(X, kfs[1]);
  for (int k : {1, 2, 3}) map->AddObservation(kfs[static_cast<size_t>(k)], 0, e);
  auto p = map->CreateMapPoint(X + Vec3(0.01, 0, 0), kfs[0]);
  map->AddObservation(kfs[0], 0, p);
  map->AddObservation(kfs[3], 1, p);
  for (const auto& point : {e, p}) {
    point->ComputeDistinctiveDescriptor();
    point->UpdateNormalAndDepth();
  }
  EXPECT_EQ(ORBmatcher().Fuse(*map, kfs[1], {p}, 3.0), 1);
  EXPECT_TRUE(p->IsBad());
  EXPECT_EQ(p->ReplacedBy(), e);
  EXPECT_EQ(e->NumObservations(), 4u);
  EXPECT_EQ(e->IndexIn(kfs[0]->Id()), std::optional<size_t>(0));
  EXPECT_EQ(e->IndexIn(kfs[3]->Id()), std::optional<size_t>(0));  // kf3 keeps its own match of E.
  EXPECT_EQ(kfs[3]->GetMapPoint(1), nullptr);
  EXPECT_EQ(map->NumMapPoints(), 1u);
  // kf0 now shares E with every other keyframe.
  kfs[0]->UpdateConnections(1);
  EXPECT_EQ(kfs[0]->GetConnectionWeights(),
            (std::vector<std::pair<KeyFrameId, int>>{{kfs[1]->Id(), 1}, {kfs[2]->Id(), 1}, {kfs[3]->Id(), 1}}));
}

TEST(TriangulationSearch, EpipolarMatchesArePreciseAndSkipMatchedKeypoints) {
  std::mt19937 rng(77);
  test::SceneOptions options;
  const auto scene = test::MakeScene(rng, options);
  Atlas atlas;
  const auto map = atlas.ActiveMap();
  const SE3 T1 = test::CameraPose(Vec3(0, 0, 0));
  const SE3 T2 = test::CameraPose(Vec3(0.5, 0.05, 0.1), Vec3(0.01, -0.04, 0.02));
  const SceneView v1 = test::RenderView(scene, T1, rng, options);
  const SceneView v2 = test::RenderView(scene, T2, rng, options, 10.f);
  const auto kf1 = map->CreateKeyFrame(test::ViewFrame(1, v1, T1));
  const auto kf2 = map->CreateKeyFrame(test::ViewFrame(2, v2, T2));

  const Mat3 F12 = ORBmatcher::ComputeF12(*kf1, *kf2);
  // Noise-free projections satisfy x1^T F12 x2 = 0.
  for (size_t s = 0; s < 20; ++s) {
    const Vec2 x1 = test::TestIntrinsics().Project(T1 * scene[s].position);
    const Vec2 x2 = test::TestIntrinsics().Project(T2 * scene[s].position);
    const Vec3 line = F12.transpose() * x1.homogeneous();
    EXPECT_LT(std::abs(line.dot(x2.homogeneous())) / line.head<2>().norm(), 1e-9);
  }
  // Keypoints of kf1 that already have a map point are not candidates.
  std::vector<size_t> associated;
  for (size_t s = 0; s < scene.size(); s += 10) {
    if (v1.keypoint_of_point[s] < 0) continue;
    auto point = map->CreateMapPoint(scene[s].position, kf1);
    map->AddObservation(kf1, static_cast<size_t>(v1.keypoint_of_point[s]), point);
    associated.push_back(static_cast<size_t>(v1.keypoint_of_point[s]));
  }
  const ORBmatcher matcher;
  const auto pairs = matcher.SearchForTriangulation(*kf1, *kf2, F12);
  Score score;
  for (size_t s = 0; s < scene.size(); ++s) {
    const int k1 = v1.keypoint_of_point[s];
    if (k1 >= 0 && v2.keypoint_of_point[s] >= 0 &&
        std::find(associated.begin(), associated.end(), static_cast<size_t>(k1)) == associated.end()) {
      ++score.expected;
    }
  }
  std::vector<char> used2(kf2->NumFeatures(), 0);
  int lookalikes = 0;
  for (size_t m = 0; m < pairs.size(); ++m) {
    const auto [i1, i2] = pairs[m];
    if (m > 0) {
      EXPECT_LT(pairs[m - 1].first, i1);
    }
    EXPECT_FALSE(used2[i2]);
    used2[i2] = 1;
    EXPECT_EQ(std::find(associated.begin(), associated.end(), i1), associated.end());
    // A look-alike of a point whose true keypoint is taken has no true partner.
    const int source = v1.source_point_of_keypoint[i1];
    if (v1.point_of_keypoint[i1] < 0 && source >= 0 && v1.keypoint_of_point[static_cast<size_t>(source)] >= 0 &&
        std::find(associated.begin(), associated.end(),
                  static_cast<size_t>(v1.keypoint_of_point[static_cast<size_t>(source)])) != associated.end()) {
      ++lookalikes;
      continue;
    }
    // Either side may be the look-alike.
    const int true1 = v1.point_of_keypoint[i1] >= 0 ? v1.point_of_keypoint[i1] : v2.point_of_keypoint[i2];
    score.Count(true1, v1.point_of_keypoint[i1] >= 0 ? v2.point_of_keypoint[i2] : v1.point_of_keypoint[i1],
                v1.point_of_keypoint[i1] >= 0 ? v2.source_point_of_keypoint[i2] : v1.source_point_of_keypoint[i1]);
  }
  score.Print("triangulation");
  std::printf("[ score    ] look-alikes of associated points matched: %d\n", lookalikes);
  // The 95 % (1 dof) epipolar gate sees noise from both images (variance 2
  // sigma^2 against a gate built for sigma^2): P(|N(0,1)| < 1.96 / sqrt 2) =
  // 0.83 of the true pairs pass in expectation.
  EXPECT_LE(score.WrongRate(), 0.002);
  EXPECT_GE(score.Precision(), 0.95);
  EXPECT_GE(score.Recall(), 0.79);
}

TEST(InitializationSearch, WindowSearchFindsLevelZeroMatches) {
  std::mt19937 rng(91);
  test::SceneOptions options;
  options.num_points = 1200;
  options.level_exponent_min = -1.0;  // Mostly level-0 keypoints.
  options.level_exponent_max = 0.5;
  const auto scene = test::MakeScene(rng, options);
  const SE3 T1 = test::CameraPose(Vec3(0, 0, 0));
  const SE3 T2 = test::CameraPose(Vec3(0.15, 0.02, 0.05), Vec3(0, 0.02, 0));
  const SceneView v1 = test::RenderView(scene, T1, rng, options);
  const SceneView v2 = test::RenderView(scene, T2, rng, options);
  const Frame f1 = test::ViewFrame(1, v1, T1);
  const Frame f2 = test::ViewFrame(2, v2, T2);
  std::vector<Vec2> previous;
  for (const auto& kp : f1.Features().UndistortedKeypoints()) previous.emplace_back(kp.pt.x, kp.pt.y);
  const double window = 100;
  const std::vector<int> matches = ORBmatcher().SearchForInitialization(f1, f2, &previous, window);
  Score score;
  for (size_t s = 0; s < scene.size(); ++s) {
    const int k1 = v1.keypoint_of_point[s], k2 = v2.keypoint_of_point[s];
    if (k1 < 0 || k2 < 0) continue;
    const auto& a = v1.keypoints[static_cast<size_t>(k1)];
    const auto& b = v2.keypoints[static_cast<size_t>(k2)];
    if (a.octave == 0 && b.octave == 0 && cv::norm(a.pt - b.pt) <= window) ++score.expected;
  }
  for (size_t i1 = 0; i1 < matches.size(); ++i1) {
    if (matches[i1] < 0) continue;
    const auto i2 = static_cast<size_t>(matches[i1]);
    score.Count(v1.point_of_keypoint[i1], v2.point_of_keypoint[i2], v2.source_point_of_keypoint[i2]);
    EXPECT_FLOAT_EQ(static_cast<float>(previous[i1].x()), f2.UndistortedKeypoint(static_cast<size_t>(matches[i1])).pt.x);
  }
  score.Print("initialization");
  ASSERT_GT(score.expected, 100);
  EXPECT_LE(score.WrongRate(), 0.002);
  EXPECT_GE(score.Precision(), 0.99);
  EXPECT_GE(score.Recall(), 0.98);
  std::vector<Vec2> wrong_size(3);
  EXPECT_THROW(ORBmatcher().SearchForInitialization(f1, f2, &wrong_size, window), Error);
}

TEST(ORBmatcherOptionsTest, CheckNamesTheProblem) {
  ORBmatcherOptions options;
  options.low_threshold = 120;
  try {
    options.Check();
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "ORBmatcher.highThreshold must be >= ORBmatcher.lowThreshold (120)");
  }
}

}  // namespace
}  // namespace fwslam
