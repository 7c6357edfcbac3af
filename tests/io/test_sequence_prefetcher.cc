// SequencePrefetcher: frames in order with Read's outcome, early stop, and
// exceptions carried to the caller's thread.
#include <gtest/gtest.h>

#include <atomic>
#include <string>

#include "fwslam/core/error.h"
#include "fwslam/io/sequence_prefetcher.h"

namespace fwslam {
namespace {

// Frame i is a 4x4 image of grey level i; frame `bad_frame` fails to decode
// and frame `throwing_frame` throws, like a video whose file went away.
class FakeSequence : public ImageSequence {
 public:
  FakeSequence(int size, int bad_frame, int throwing_frame)
      : ImageSequence("fake", Source::kImageFolder), bad_frame_(bad_frame), throwing_frame_(throwing_frame) {
    for (int i = 0; i < size; ++i) timestamps_.push_back(i / 30.0);
  }
  Frame Read(std::size_t i) override {
    ++reads;
    CheckIndex(i);
    if (static_cast<int>(i) == throwing_frame_) throw Error(FrameName(i) + ": the file went away");
    Frame frame;
    if (static_cast<int>(i) == bad_frame_) {
      frame.error = FrameName(i) + ": cannot decode image";
    } else {
      frame.image = cv::Mat(4, 4, CV_8UC1, cv::Scalar(static_cast<double>(i)));
    }
    return frame;
  }
  std::string FrameName(std::size_t i) const override { return "fake frame " + std::to_string(i); }
  std::atomic<int> reads{0};

 private:
  int bad_frame_;
  int throwing_frame_;
};

TEST(SequencePrefetcher, DeliversEveryFrameInOrderWithReadsOutcome) {
  FakeSequence sequence(20, 7, -1);
  SequencePrefetcher prefetcher(sequence, 15, 2);
  for (std::size_t i = 0; i < 15; ++i) {
    const auto item = prefetcher.Next();
    ASSERT_TRUE(item);
    EXPECT_EQ(item->index, i);
    if (i == 7) {
      EXPECT_EQ(item->frame.error, "fake frame 7: cannot decode image");
      EXPECT_TRUE(item->frame.image.empty());
    } else {
      ASSERT_TRUE(item->frame.ok()) << item->frame.error;
      EXPECT_EQ(item->frame.image.at<uint8_t>(0, 0), i);
    }
  }
  EXPECT_FALSE(prefetcher.Next());
  EXPECT_FALSE(prefetcher.Next());
  EXPECT_EQ(sequence.reads, 15) << "only the frames asked for are read";
}

TEST(SequencePrefetcher, StoppingEarlyReadsAtMostDepthFramesAhead) {
  FakeSequence sequence(100, -1, -1);
  {
    SequencePrefetcher prefetcher(sequence, 100, 3);
    ASSERT_TRUE(prefetcher.Next());
  }  // The destructor stops and joins the reader.
  // One taken, three waiting and at most one being read when it stopped.
  EXPECT_LE(sequence.reads, 5);
}

TEST(SequencePrefetcher, ReadExceptionReachesTheCallerAfterTheFramesBeforeIt) {
  FakeSequence sequence(10, -1, 4);
  SequencePrefetcher prefetcher(sequence, 10, 2);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto item = prefetcher.Next();
    ASSERT_TRUE(item);
    EXPECT_EQ(item->index, i);
  }
  try {
    prefetcher.Next();
    FAIL() << "expected the read error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "fake frame 4: the file went away");
  }
  EXPECT_FALSE(prefetcher.Next());
  EXPECT_EQ(sequence.reads, 5) << "reading stops at the error";
}

TEST(SequencePrefetcher, RejectsBadArguments) {
  FakeSequence sequence(3, -1, -1);
  EXPECT_THROW(SequencePrefetcher(sequence, 4, 2), Error);
  EXPECT_THROW(SequencePrefetcher(sequence, 3, 0), Error);
}

}  // namespace
}  // namespace fwslam
