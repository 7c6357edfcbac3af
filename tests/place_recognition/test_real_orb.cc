// Place recognition on real ORB features (the project's ORBextractor) of
// procedural images: the database finds the keyframe of a rotated, shifted and
// brightened view of an image, and SearchByBoW's matches agree with the known
// image warp.

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "fwslam/core/timer.h"
#include "fwslam/features/orb_extractor.h"
#include "fwslam/place_recognition/key_frame_database.h"
#include "fwslam/place_recognition/relocalization_query.h"
#include "place_test_helpers.h"

namespace fwslam {
namespace {

/// Grey image of random overlapping blobs and bars, lightly blurred: corners
/// of many scales and contrasts, different for every seed.
cv::Mat ProceduralImage(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> x(0, test::kTestWidth), y(0, test::kTestHeight), grey(0, 255), radius(4, 40);
  cv::Mat image(test::kTestHeight, test::kTestWidth, CV_8UC1, cv::Scalar(grey(rng)));
  for (int i = 0; i < 260; ++i) {
    const cv::Scalar colour(grey(rng));
    if (i % 2 == 0) {
      cv::circle(image, {x(rng), y(rng)}, radius(rng), colour, cv::FILLED, cv::LINE_AA);
    } else {
      const cv::Point corner(x(rng), y(rng));
      cv::rectangle(image, corner, corner + cv::Point(radius(rng), radius(rng)), colour, cv::FILLED);
    }
  }
  cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8);
  return image;
}

struct Extracted {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

Extracted Extract(ORBextractor& extractor, const cv::Mat& image) {
  Extracted out;
  extractor.Extract(image, cv::Mat(), &out.keypoints, &out.descriptors);
  return out;
}

Frame FrameOf(uint64_t id, const Extracted& e, const ORBextractor& extractor) {
  FrameFeatures features;
  features.keypoints = e.keypoints;
  features.descriptors = e.descriptors;
  features.pyramid = ScalePyramid::Make(extractor.NumLevels(), extractor.ScaleFactor());
  Frame frame(FrameId(id), static_cast<double>(id), std::move(features), test::TestIntrinsics(), test::kTestWidth,
              test::kTestHeight);
  frame.SetPose(SE3::Identity());
  return frame;
}

TEST(RealOrbPlaceRecognition, RotatedShiftedBrighterViewFindsItsKeyFrameWithGeometricallyCorrectMatches) {
  constexpr int kImages = 12;
  constexpr int kTarget = 5;
  constexpr double kRotationDeg = 20.0;
  constexpr double kShiftX = 15.0, kShiftY = -10.0;
  constexpr double kBrightness = 25.0;
  const auto vocabulary = test::ProjectVocabulary();
  ORBextractor extractor(ORBextractorConfig{});
  test::TestMap map;
  KeyFrameDatabase database(vocabulary);
  std::vector<std::shared_ptr<KeyFrame>> keyframes;
  std::vector<cv::Mat> images;
  for (int i = 0; i < kImages; ++i) {
    images.push_back(ProceduralImage(static_cast<uint32_t>(100 + i)));
    const Frame frame = FrameOf(static_cast<uint64_t>(i), Extract(extractor, images.back()), extractor);
    const auto keyframe = map.map().CreateKeyFrame(frame);
    for (size_t k = 0; k < keyframe->NumFeatures(); ++k) {
      map.map().AddObservation(keyframe, k, map.map().CreateMapPoint(Vec3(0, 0, 5), keyframe));
    }
    database.Add(keyframe);
    keyframes.push_back(keyframe);
  }

  const cv::Point2f centre(test::kTestWidth / 2.f, test::kTestHeight / 2.f);
  cv::Mat warp = cv::getRotationMatrix2D(centre, kRotationDeg, 1.0);
  warp.at<double>(0, 2) += kShiftX;
  warp.at<double>(1, 2) += kShiftY;
  cv::Mat view;
  cv::warpAffine(images[kTarget], view, warp, images[kTarget].size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  view.convertTo(view, CV_8U, 1.0, kBrightness);
  const Frame frame = FrameOf(1000, Extract(extractor, view), extractor);
  const Timer timer;
  const BowFeatures frame_bow = vocabulary->Compute(frame.Features());
  const std::vector<RelocalizationCandidate> candidates = QueryRelocalization(database, frame, frame_bow);
  const double query_ms = timer.ElapsedMs();

  const std::vector<PlaceCandidate> places = database.DetectRelocalizationCandidates(frame_bow.bow);
  ASSERT_FALSE(places.empty());
  EXPECT_EQ(places[0].keyframe, keyframes[kTarget]);
  ASSERT_FALSE(candidates.empty());
  ASSERT_EQ(candidates[0].place.keyframe, keyframes[kTarget]);

  // A match is right when the warp carries the keyframe keypoint onto the
  // frame keypoint, within 2 pixels at the keypoint's level.
  size_t right = 0;
  const std::vector<BowMatch>& matches = candidates[0].matches;
  for (const BowMatch& m : matches) {
    const cv::KeyPoint& a = keyframes[kTarget]->UndistortedKeypoint(m.keyframe_index);
    const cv::KeyPoint& b = frame.UndistortedKeypoint(m.frame_index);
    const double wx = warp.at<double>(0, 0) * a.pt.x + warp.at<double>(0, 1) * a.pt.y + warp.at<double>(0, 2);
    const double wy = warp.at<double>(1, 0) * a.pt.x + warp.at<double>(1, 1) * a.pt.y + warp.at<double>(1, 2);
    const double tolerance = 2.0 * frame.Pyramid().scale_factors[static_cast<size_t>(b.octave)];
    right += std::hypot(wx - b.pt.x, wy - b.pt.y) <= tolerance;
  }
  const double precision = static_cast<double>(right) / static_cast<double>(matches.size());
  std::printf("real ORB, %d keyframes, %zu query keypoints: top score %.3f (next %.3f), %zu BoW matches, "
              "%.1f %% geometrically right; BoW + QueryRelocalization %.2f ms\n",
              kImages, frame.NumFeatures(), places[0].score, places.size() > 1 ? places[1].score : 0.0,
              matches.size(), 100 * precision, query_ms);
  EXPECT_GE(matches.size(), 200u);
  EXPECT_GE(precision, 0.95);
}

}  // namespace
}  // namespace fwslam
