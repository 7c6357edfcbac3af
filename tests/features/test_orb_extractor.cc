#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>

#include "fwslam/features/keypoint_distribution.h"
#include "fwslam/features/orb_extractor.h"
#include "procedural_image.h"

namespace fwslam {
namespace {

ORBextractorConfig Config(int features) {
  ORBextractorConfig config;
  config.num_features = features;
  return config;
}

struct Extraction {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};

Extraction Extract(ORBextractor& extractor, const cv::Mat& image, const cv::Mat& mask = cv::Mat()) {
  Extraction e;
  extractor.Extract(image, mask, &e.keypoints, &e.descriptors);
  return e;
}

TEST(ORBextractor, LevelBudgetsFollowTheAreaSeries) {
  ORBextractor extractor(Config(1000));
  const std::vector<int>& budget = extractor.FeaturesPerLevel();
  ASSERT_EQ(budget.size(), 8u);
  int total = 0;
  for (size_t l = 0; l < budget.size(); ++l) {
    total += budget[l];
    if (l > 0) {
      EXPECT_NEAR(budget[l], budget[l - 1] / 1.44, 1.0) << "level " << l;
    }
  }
  EXPECT_EQ(total, 1000);
  EXPECT_FLOAT_EQ(extractor.ScaleFactors()[3], 1.2f * 1.2f * 1.2f);
  EXPECT_FLOAT_EQ(extractor.LevelSigma2()[2], std::pow(1.2f, 4.f));
  EXPECT_FLOAT_EQ(extractor.InverseLevelSigma2()[2] * extractor.LevelSigma2()[2], 1.f);
}

TEST(ORBextractor, FillsTheBudgetEvenlyOverTheImage) {
  const cv::Mat image = testing::ProceduralTexture({640, 480}, 7);
  ORBextractor extractor(Config(1000));
  const Extraction e = Extract(extractor, image);
  ASSERT_EQ(e.descriptors.rows, static_cast<int>(e.keypoints.size()));
  EXPECT_EQ(e.descriptors.cols, 32);
  EXPECT_GE(e.keypoints.size(), 980u);
  EXPECT_LE(e.keypoints.size(), 1000u);

  // Levels populated as budgeted (within 10 %), keypoints sorted by level.
  std::vector<int> per_level(8, 0);
  for (size_t i = 0; i < e.keypoints.size(); ++i) {
    const cv::KeyPoint& k = e.keypoints[i];
    ++per_level[static_cast<size_t>(k.octave)];
    if (i > 0) {
      EXPECT_GE(k.octave, e.keypoints[i - 1].octave);
    }
    const float scale = extractor.ScaleFactors()[static_cast<size_t>(k.octave)];
    EXPECT_FLOAT_EQ(k.size, 31.f * scale);
    EXPECT_GE(k.angle, 0.f);
    EXPECT_LT(k.angle, 360.f);
    EXPECT_GE(k.pt.x, 19.f * scale - 0.01f);
    EXPECT_LE(k.pt.x, 640.f - 19.f * scale);
    EXPECT_GE(k.pt.y, 19.f * scale - 0.01f);
    EXPECT_LE(k.pt.y, 480.f - 19.f * scale);
  }
  for (size_t l = 0; l < 8; ++l) {
    EXPECT_NEAR(per_level[l], extractor.FeaturesPerLevel()[l], 0.1 * extractor.FeaturesPerLevel()[l] + 1)
        << "level " << l;
  }

  // Spread: 8 x 6 cells of 80 px over level 0; every cell holds keypoints and
  // none holds more than 2.5 times the mean.
  std::vector<int> cells(48, 0);
  for (const cv::KeyPoint& k : e.keypoints) {
    const int cx = std::min(7, static_cast<int>(k.pt.x / 80.f));
    const int cy = std::min(5, static_cast<int>(k.pt.y / 80.f));
    ++cells[static_cast<size_t>(cy * 8 + cx)];
  }
  const double mean = static_cast<double>(e.keypoints.size()) / cells.size();
  for (size_t c = 0; c < cells.size(); ++c) {
    EXPECT_GE(cells[c], 0.3 * mean) << "cell " << c;
    EXPECT_LE(cells[c], 2.5 * mean) << "cell " << c;
  }
}

TEST(ORBextractor, DescriptorsEqualOpenCVsForTheSameKeypoints) {
  const cv::Mat image = testing::ProceduralTexture({640, 480}, 3);
  ORBextractor extractor(Config(1000));
  const Extraction e = Extract(extractor, image);
  // A full 8-level cv::ORB with our scale factor and edge threshold, given our
  // keypoints (sorted by level, so it keeps their order).
  cv::Ptr<cv::ORB> orb = cv::ORB::create(1000, 1.2f, 8, ORBextractor::kEdgeThreshold, 0, 2,
                                         cv::ORB::HARRIS_SCORE, ORBextractor::kPatchSize, 20);
  std::vector<cv::KeyPoint> keypoints = e.keypoints;
  cv::Mat reference;
  orb->compute(image, keypoints, reference);
  ASSERT_EQ(keypoints.size(), e.keypoints.size());
  ASSERT_EQ(reference.rows, e.descriptors.rows);
  int different = 0;
  for (size_t i = 0; i < keypoints.size(); ++i) {
    ASSERT_EQ(keypoints[i].pt, e.keypoints[i].pt);
    if (cv::norm(reference.row(static_cast<int>(i)), e.descriptors.row(static_cast<int>(i)), cv::NORM_HAMMING) != 0)
      ++different;
  }
  EXPECT_EQ(different, 0);
}

TEST(ORBextractor, NoKeypointOnOrNearMaskedPixels) {
  const cv::Mat image = testing::ProceduralTexture({640, 480}, 5);
  cv::Mat mask(image.size(), CV_8U, cv::Scalar(255));
  mask(cv::Rect(200, 150, 180, 120)).setTo(0);  // A hole.
  mask(cv::Rect(0, 0, 640, 40)).setTo(0);       // A black band as a stabilizer border leaves.
  mask(cv::Rect(560, 0, 80, 480)).setTo(0);
  ORBextractor extractor(Config(1000));
  const Extraction e = Extract(extractor, image, mask);
  EXPECT_GE(e.keypoints.size(), 950u);
  std::vector<int> per_level(8, 0);
  for (const cv::KeyPoint& k : e.keypoints) {
    ++per_level[static_cast<size_t>(k.octave)];
    const float reach = 19.f * extractor.ScaleFactors()[static_cast<size_t>(k.octave)];
    const cv::Rect patch(cvFloor(k.pt.x - reach), cvFloor(k.pt.y - reach), cvCeil(2 * reach) + 1,
                         cvCeil(2 * reach) + 1);
    const cv::Rect clipped = patch & cv::Rect(0, 0, 640, 480);
    EXPECT_EQ(cv::countNonZero(mask(clipped) == 0), 0) << k.pt << " level " << k.octave;
  }
  for (size_t l = 0; l < 6; ++l) EXPECT_GT(per_level[l], 0) << "level " << l;
}

TEST(ORBextractor, DeterministicAcrossRunsAndThreadCounts) {
  const cv::Mat image = testing::ProceduralTexture({640, 480}, 9);
  ORBextractor a(Config(1000)), b(Config(1000));
  const Extraction first = Extract(a, image);
  const Extraction again = Extract(a, image);
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const Extraction single = Extract(b, image);
  cv::setNumThreads(threads);
  for (const Extraction* other : {&again, &single}) {
    ASSERT_EQ(other->keypoints.size(), first.keypoints.size());
    for (size_t i = 0; i < first.keypoints.size(); ++i) {
      EXPECT_EQ(other->keypoints[i].pt, first.keypoints[i].pt);
      EXPECT_EQ(other->keypoints[i].angle, first.keypoints[i].angle);
      EXPECT_EQ(other->keypoints[i].octave, first.keypoints[i].octave);
    }
    EXPECT_EQ(cv::norm(other->descriptors, first.descriptors, cv::NORM_HAMMING), 0);
  }
}

TEST(ORBextractor, OrientationTurnsWithTheImage) {
  const cv::Mat image = testing::ProceduralTexture({480, 480}, 4);
  cv::Mat rotated;
  cv::rotate(image, rotated, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (H-1-y, x).
  ORBextractor extractor(Config(500));
  const Extraction e = Extract(extractor, image);
  const Extraction r = Extract(extractor, rotated);
  std::map<std::pair<int, int>, float> rotated_angles;
  for (const cv::KeyPoint& k : r.keypoints) {
    if (k.octave == 0) rotated_angles[{cvRound(k.pt.x), cvRound(k.pt.y)}] = k.angle;
  }
  int common = 0, consistent = 0;
  for (const cv::KeyPoint& k : e.keypoints) {
    if (k.octave != 0) continue;
    auto it = rotated_angles.find({479 - cvRound(k.pt.y), cvRound(k.pt.x)});
    if (it == rotated_angles.end()) continue;
    ++common;
    // A clockwise turn on screen adds 90 degrees in y-down image coordinates.
    float difference = std::fmod(it->second - k.angle - 90.f + 720.f, 360.f);
    if (difference > 180.f) difference -= 360.f;
    if (std::abs(difference) < 0.01f) ++consistent;
  }
  EXPECT_GE(common, 50);
  EXPECT_EQ(consistent, common);
}

TEST(ORBextractor, RejectsBadInputs) {
  ORBextractor extractor(Config(100));
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  const cv::Mat colour(100, 100, CV_8UC3, cv::Scalar::all(0));
  try {
    extractor.Extract(colour, cv::Mat(), &keypoints, &descriptors);
    FAIL() << "no throw";
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(), "ORBextractor: image must be a non-empty CV_8UC1");
  }
  const cv::Mat grey(100, 100, CV_8U, cv::Scalar(0));
  const cv::Mat small_mask(50, 50, CV_8U, cv::Scalar(255));
  EXPECT_THROW(extractor.Extract(grey, small_mask, &keypoints, &descriptors), Error);
  ORBextractorConfig bad;
  bad.num_levels = 0;
  EXPECT_THROW(ORBextractor{bad}, Error);
  // A flat image has no corners: an empty, well-formed result.
  extractor.Extract(grey, cv::Mat(), &keypoints, &descriptors);
  EXPECT_TRUE(keypoints.empty());
  EXPECT_EQ(descriptors.rows, 0);
}

TEST(DistributeQuadtree, KeepsTheStrongestPerNodeAndSpreads) {
  // A dense cluster in one corner plus a sparse grid: the cluster must not eat
  // the budget.
  std::vector<cv::KeyPoint> keypoints;
  for (int i = 0; i < 400; ++i) keypoints.emplace_back(cv::Point2f(5.f + i % 20, 5.f + i / 20), 1.f, -1.f, 10.f + i);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) keypoints.emplace_back(cv::Point2f(50.f + 40.f * x, 50.f + 40.f * y), 1.f, -1.f, 1.f);
  const std::vector<int> kept = DistributeQuadtree(keypoints, cv::Rect2f(0, 0, 440, 440), 120);
  EXPECT_LE(kept.size(), 120u);
  int cluster = 0;
  for (int index : kept) cluster += index < 400 ? 1 : 0;
  EXPECT_GE(static_cast<int>(kept.size()) - cluster, 95);  // Most of the sparse grid survives.
  EXPECT_LE(cluster, 25);
  // The single strongest keypoint always survives.
  EXPECT_NE(std::find(kept.begin(), kept.end(), 399), kept.end());
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
}

}  // namespace
}  // namespace fwslam
