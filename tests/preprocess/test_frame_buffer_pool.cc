// FrameBufferPool: a copy reuses a buffer only once nobody else holds it.

#include <gtest/gtest.h>

#include <thread>

#include "fwslam/preprocess/frame_buffer_pool.h"

namespace fwslam {
namespace {

cv::Mat Frame(int value) { return cv::Mat(720, 1280, CV_8UC3, cv::Scalar::all(value)); }

TEST(FrameBufferPool, ReusesABufferOnceItsCopyIsReleased) {
  FrameBufferPool pool(4);
  const uchar* first_data = nullptr;
  {
    const cv::Mat copy = pool.Copy(Frame(1));
    first_data = copy.data;
    EXPECT_EQ(copy.at<cv::Vec3b>(10, 10)[0], 1);
  }
  const cv::Mat again = pool.Copy(Frame(2));
  EXPECT_EQ(again.data, first_data);  // Released: the same buffer, rewritten.
  EXPECT_EQ(again.at<cv::Vec3b>(719, 1279)[2], 2);
  EXPECT_EQ(pool.NumBuffers(), 1u);
}

TEST(FrameBufferPool, NeverHandsOutABufferStillHeld) {
  FrameBufferPool pool(2);
  const cv::Mat a = pool.Copy(Frame(1));
  const cv::Mat b = pool.Copy(Frame(2));
  const cv::Mat c = pool.Copy(Frame(3));  // Pool full and in use: a plain clone.
  EXPECT_NE(a.data, b.data);
  EXPECT_NE(c.data, a.data);
  EXPECT_NE(c.data, b.data);
  EXPECT_EQ(a.at<cv::Vec3b>(0, 0)[0], 1);
  EXPECT_EQ(b.at<cv::Vec3b>(0, 0)[0], 2);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 0)[0], 3);
  EXPECT_EQ(pool.NumBuffers(), 2u);
}

TEST(FrameBufferPool, ABufferReleasedInAnotherThreadIsReused) {
  FrameBufferPool pool(2);
  cv::Mat copy = pool.Copy(Frame(5));
  const uchar* data = copy.data;
  std::thread user([held = std::move(copy)]() mutable { held.release(); });
  user.join();
  EXPECT_EQ(pool.Copy(Frame(6)).data, data);
}

TEST(FrameBufferPool, ANewSizeTakesTheRoomOfAFreeBufferOfTheOldOne) {
  FrameBufferPool pool(1);
  { const cv::Mat colour = pool.Copy(Frame(1)); }
  const uchar* data = nullptr;
  {
    const cv::Mat grey = pool.Copy(cv::Mat(360, 640, CV_8UC1, cv::Scalar(9)));
    EXPECT_EQ(grey.size(), cv::Size(640, 360));
    EXPECT_EQ(grey.type(), CV_8UC1);
    EXPECT_EQ(grey.at<uchar>(359, 639), 9);
    data = grey.data;
  }
  // The grey buffer replaced the colour one and is reused in turn.
  EXPECT_EQ(pool.Copy(cv::Mat(360, 640, CV_8UC1, cv::Scalar(3))).data, data);
  EXPECT_EQ(pool.NumBuffers(), 1u);
}

}  // namespace
}  // namespace fwslam
