#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fwslam/map/atlas.h"
#include "map_test_helpers.h"

namespace fwslam {
namespace {

/// Copy of `base` with bits [first, first + count) flipped.
cv::Mat FlipRange(const cv::Mat& base, int first, int count) {
  cv::Mat out = base.clone();
  for (int b = first; b < first + count; ++b) out.at<uint8_t>(0, b / 8) ^= static_cast<uint8_t>(1u << (b % 8));
  return out;
}

TEST(MapPointTest, DescriptorNormalAndDistanceRange) {
  std::mt19937 rng(5);
  Atlas atlas;
  const auto map = atlas.ActiveMap();
  const cv::Mat base = test::RandomDescriptor(rng);
  // Five views; view 2 holds the base, the others differ from it in disjoint
  // bit ranges of 4, 8, 12 and 40 bits. Lower medians of each row (self
  // included): base 8, then 12, 12, 16, 44, so the base is the representative.
  const std::vector<cv::Mat> views = {FlipRange(base, 0, 8), FlipRange(base, 8, 4), base,
                                      FlipRange(base, 20, 12), FlipRange(base, 40, 40)};
  const Vec3 position(0.5, -0.2, 6.0);
  const int reference_octave = 2;
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  for (size_t k = 0; k < views.size(); ++k) {
    const Vec3 center(0.4 * static_cast<double>(k), 0.1 * static_cast<double>(k), 0);
    const SE3 T_c_w = test::CameraPose(center);
    const Vec2 px = test::TestIntrinsics().Project(T_c_w * position);
    const Frame frame = test::MakeFrame(k, {test::MakeKeypoint(px.x(), px.y(), k == 0 ? reference_octave : 0)},
                                        {views[k]}, T_c_w);
    keyframes.push_back(map->CreateKeyFrame(frame));
  }
  auto point = map->CreateMapPoint(position, keyframes[0]);
  for (const auto& keyframe : keyframes) map->AddObservation(keyframe, 0, point);
  point->ComputeDistinctiveDescriptor();
  point->UpdateNormalAndDepth();

  ASSERT_FALSE(point->Descriptor().empty());
  EXPECT_EQ(DescriptorDistance(point->Descriptor(), 0, base, 0), 0);

  Vec3 normal_sum = Vec3::Zero();
  for (const auto& keyframe : keyframes) normal_sum += (position - keyframe->CameraCenter()).normalized();
  EXPECT_LT((point->Normal() - normal_sum.normalized()).norm(), 1e-12);

  const ScalePyramid& pyramid = keyframes[0]->Pyramid();
  const double distance = (position - keyframes[0]->CameraCenter()).norm();
  const double max_distance = distance * std::pow(1.2, reference_octave);
  EXPECT_NEAR(point->MaxDistance(), max_distance, 1e-12);
  EXPECT_NEAR(point->MinDistance(), max_distance / std::pow(1.2, 7), 1e-12);

  // Scale prediction: level ceil(log_1.2(max / d)), clamped to the pyramid.
  EXPECT_EQ(point->PredictScale(max_distance, pyramid), 0);
  EXPECT_EQ(point->PredictScale(max_distance * 2, pyramid), 0);
  EXPECT_EQ(point->PredictScale(max_distance / std::pow(1.2, 2.5), pyramid), 3);
  EXPECT_EQ(point->PredictScale(max_distance / std::pow(1.2, 0.2), pyramid), 1);
  EXPECT_EQ(point->PredictScale(max_distance / 100, pyramid), 7);
  EXPECT_EQ(point->PredictScale(distance, pyramid), reference_octave);

  // The reference moves to the oldest remaining observer when erased.
  EXPECT_EQ(point->ReferenceKeyFrame(), keyframes[0]);
  map->EraseObservation(keyframes[0], 0);
  EXPECT_EQ(point->ReferenceKeyFrame(), keyframes[1]);
  EXPECT_EQ(point->FirstKeyFrameId(), keyframes[0]->Id());
  EXPECT_EQ(point->NumObservations(), 4u);
}

TEST(MapPointTest, FoundRatioCountsVisibleAndFound) {
  std::mt19937 rng(6);
  Atlas atlas;
  const auto map = atlas.ActiveMap();
  const auto keyframe = map->CreateKeyFrame(test::MakeGridFrame(0, 4, SE3::Identity(), rng));
  auto point = map->CreateMapPoint(Vec3(0, 0, 3), keyframe);
  EXPECT_DOUBLE_EQ(point->FoundRatio(), 1.0);
  point->IncreaseVisible(3);
  point->IncreaseFound(1);
  EXPECT_EQ(point->Visible(), 4);
  EXPECT_EQ(point->Found(), 2);
  EXPECT_DOUBLE_EQ(point->FoundRatio(), 0.5);
}

}  // namespace
}  // namespace fwslam
