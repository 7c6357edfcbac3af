#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "fwslam/core/error.h"
#include "fwslam/io/image_sequence.h"

#include "../testing/error_message.h"

namespace fwslam {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 64;
constexpr int kHeight = 48;

// Frame i: a flat grey level 20 + 10 i, so a read frame tells its index.
cv::Mat TestFrame(int i) { return cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar::all(20 + 10 * i)); }

int FrameIndexOf(const cv::Mat& image) {
  return static_cast<int>(std::lround((cv::mean(image)[0] - 20.0) / 10.0));
}

// A fresh empty folder under the test data directory.
fs::path Folder(const std::string& name) {
  const fs::path folder = fs::path(FWSLAM_TEST_DATA_DIR) / "image_sequence" / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

void WriteText(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

void WriteFrames(const fs::path& dir, int count, const std::string& extension = ".png") {
  fs::create_directories(dir);
  for (int i = 0; i < count; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d", i);
    cv::imwrite((dir / (name + extension)).string(), TestFrame(i));
  }
}

std::string OpenError(const std::string& path, double fps = 30.0) {
  return test::ErrorMessage([&] { ImageSequence::Open(path, fps); });
}

// An MJPG AVI of TestFrame(0 .. count-1) at 25 fps.
void WriteVideo(const std::string& path, int count) {
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(kWidth, kHeight));
  ASSERT_TRUE(writer.isOpened()) << path;
  for (int i = 0; i < count; ++i) writer.write(TestFrame(i));
}

void ExpectFramesInOrder(ImageSequence& sequence, int count) {
  ASSERT_EQ(sequence.size(), static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    const ImageSequence::Frame frame = sequence.Read(i);
    ASSERT_TRUE(frame.ok()) << frame.error;
    EXPECT_EQ(frame.image.cols, kWidth);
    EXPECT_EQ(frame.image.rows, kHeight);
    EXPECT_EQ(frame.image.type(), CV_8UC3);
    EXPECT_EQ(FrameIndexOf(frame.image), i);
  }
}

TEST(ImageSequence, SequenceFolderWithTimesTxt) {
  const fs::path folder = Folder("times");
  WriteFrames(folder / "images", 4);
  WriteText(folder / "times.txt", "# timestamp [s]\n0.5\n0.55\n\n0.6125\n0.7\n");
  WriteText(folder / "rgb.txt", "0 images/000000.png\n");  // times.txt wins.
  const auto sequence = ImageSequence::Open(folder.string(), 30.0);
  EXPECT_EQ(sequence->source(), ImageSequence::Source::kSequenceFolder);
  EXPECT_EQ(sequence->timestamps(), (std::vector<double>{0.5, 0.55, 0.6125, 0.7}));
  EXPECT_EQ(sequence->FrameName(2), (folder / "images" / "000002.png").string());
  EXPECT_EQ(sequence->Describe(), folder.string() + ": sequence folder, 4 frames, timestamps from " +
                                      (folder / "times.txt").string());
  ExpectFramesInOrder(*sequence, 4);
}

TEST(ImageSequence, TimesTxtBesideTheImages) {
  const fs::path folder = Folder("times_flat");
  WriteFrames(folder, 3);
  WriteText(folder / "times.txt", "10.0\n10.5\n11.0\n");
  const auto sequence = ImageSequence::Open(folder.string(), 30.0);
  EXPECT_EQ(sequence->source(), ImageSequence::Source::kSequenceFolder);
  EXPECT_EQ(sequence->timestamps(), (std::vector<double>{10.0, 10.5, 11.0}));
  ExpectFramesInOrder(*sequence, 3);
}

TEST(ImageSequence, NanosecondTimesTxt) {
  const fs::path folder = Folder("times_ns");
  WriteFrames(folder / "images", 2);
  WriteText(folder / "times.txt", "1403636579763555584\n1403636579813555456\n");
  const auto sequence = ImageSequence::Open(folder.string(), 30.0);
  EXPECT_NEAR(sequence->timestamp(0), 1403636579.763555584, 1e-6);
  EXPECT_NEAR(sequence->timestamp(1) - sequence->timestamp(0), 0.05, 1e-6);
}

TEST(ImageSequence, SequenceFolderWithRgbTxt) {
  const fs::path folder = Folder("rgb");
  WriteFrames(folder / "rgb", 3);
  WriteText(folder / "rgb.txt",
            "# color images\n# file: 'rgbd_dataset_freiburg1_xyz.bag'\n# timestamp filename\n"
            "1305031102.175304 rgb/000000.png\n1305031102.211214 rgb/000001.png\n"
            "1305031102.243211 rgb/000002.png\n");
  const auto sequence = ImageSequence::Open(folder.string(), 30.0);
  EXPECT_EQ(sequence->source(), ImageSequence::Source::kSequenceFolder);
  EXPECT_EQ(sequence->timestamps(),
            (std::vector<double>{1305031102.175304, 1305031102.211214, 1305031102.243211}));
  ExpectFramesInOrder(*sequence, 3);
}

TEST(ImageSequence, SequenceFolderWithoutTimestampsUsesFallbackFps) {
  const fs::path folder = Folder("no_times");
  WriteFrames(folder / "images", 3);
  const auto sequence = ImageSequence::Open(folder.string(), 20.0);
  EXPECT_EQ(sequence->source(), ImageSequence::Source::kSequenceFolder);
  EXPECT_EQ(sequence->timestamps(), (std::vector<double>{0.0, 0.05, 0.1}));
  EXPECT_EQ(sequence->Describe(),
            folder.string() + ": sequence folder, 3 frames, timestamps from the fallback frame rate (20 fps)");
  ExpectFramesInOrder(*sequence, 3);
}

TEST(ImageSequence, PlainFolderSortedByNameAnyFormat) {
  const fs::path folder = Folder("plain");
  // Written out of order, in two formats, with a non-image file beside them.
  cv::imwrite((folder / "frame_b.jpg").string(), TestFrame(1));
  cv::imwrite((folder / "frame_c.BMP").string(), TestFrame(2));
  cv::imwrite((folder / "frame_a.png").string(), TestFrame(0));
  WriteText(folder / "notes.txt", "not an image\n");
  const auto sequence = ImageSequence::Open(folder.string(), 10.0);
  EXPECT_EQ(sequence->source(), ImageSequence::Source::kImageFolder);
  EXPECT_EQ(sequence->timestamps(), (std::vector<double>{0.0, 0.1, 0.2}));
  EXPECT_EQ(sequence->FrameName(0), (folder / "frame_a.png").string());
  EXPECT_EQ(sequence->FrameName(2), (folder / "frame_c.BMP").string());
  ExpectFramesInOrder(*sequence, 3);
}

TEST(ImageSequence, GreyAndSixteenBitImagesReadAsEightBit) {
  const fs::path folder = Folder("grey");
  cv::imwrite((folder / "a.png").string(), cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(77)));
  cv::imwrite((folder / "b.png").string(), cv::Mat(kHeight, kWidth, CV_16UC1, cv::Scalar(200 * 256)));
  const auto sequence = ImageSequence::Open(folder.string(), 30.0);
  const auto grey = sequence->Read(0);
  ASSERT_TRUE(grey.ok()) << grey.error;
  EXPECT_EQ(grey.image.type(), CV_8UC1);
  EXPECT_EQ(grey.image.at<uint8_t>(10, 10), 77);
  const auto deep = sequence->Read(1);
  ASSERT_TRUE(deep.ok()) << deep.error;
  EXPECT_EQ(deep.image.type(), CV_8UC1);
  EXPECT_EQ(deep.image.at<uint8_t>(10, 10), 200);
}

TEST(ImageSequence, CorruptImageInTheMiddleIsReportedNotFatal) {
  const fs::path folder = Folder("corrupt");
  WriteFrames(folder / "images", 5);
  WriteText(folder / "images" / "000002.png", "\x89PNG\r\n\x1a\n truncated");
  fs::remove(folder / "images" / "000003.png");
  WriteText(folder / "rgb.txt",
            "0.0 images/000000.png\n0.1 images/000001.png\n0.2 images/000002.png\n"
            "0.3 images/000003.png\n0.4 images/000004.png\n");
  const auto sequence = ImageSequence::Open(folder.string(), 30.0);
  ASSERT_EQ(sequence->size(), 5u);
  EXPECT_TRUE(sequence->Read(1).ok());
  const auto corrupt = sequence->Read(2);
  EXPECT_FALSE(corrupt.ok());
  EXPECT_TRUE(corrupt.image.empty());
  EXPECT_EQ(corrupt.error, (folder / "images" / "000002.png").string() +
                               ": cannot decode image (corrupt or unsupported format)");
  const auto missing = sequence->Read(3);
  EXPECT_EQ(missing.error, (folder / "images" / "000003.png").string() + ": image file is missing");
  const auto next = sequence->Read(4);
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(FrameIndexOf(next.image), 4);
}

TEST(ImageSequence, VideoFileReadsFramesAndContainerTimestamps) {
  const fs::path folder = Folder("video");
  const std::string video = (folder / "clip.avi").string();
  ASSERT_NO_FATAL_FAILURE(WriteVideo(video, 6));
  const auto sequence = ImageSequence::Open(video, 30.0);
  EXPECT_EQ(sequence->source(), ImageSequence::Source::kVideo);
  ASSERT_EQ(sequence->size(), 6u);
  for (size_t i = 0; i < 6; ++i) EXPECT_NEAR(sequence->timestamp(i), i / 25.0, 1e-9);
  EXPECT_EQ(sequence->FrameName(3), video + " frame 3");
  EXPECT_TRUE(sequence->warnings().empty());
  ExpectFramesInOrder(*sequence, 6);
  // Skipping ahead and going back both land on the right frame.
  const auto back = sequence->Read(1);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(FrameIndexOf(back.image), 1);
  const auto ahead = sequence->Read(4);
  ASSERT_TRUE(ahead.ok());
  EXPECT_EQ(FrameIndexOf(ahead.image), 4);
}

TEST(ImageSequence, TruncatedVideoKeepsTheReadableFramesAndWarns) {
  const fs::path folder = Folder("truncated_video");
  const std::string video = (folder / "clip.avi").string();
  ASSERT_NO_FATAL_FAILURE(WriteVideo(video, 10));
  // Cut off the last tenth: the end of the last frames and the AVI index.
  fs::resize_file(video, fs::file_size(video) * 9 / 10);
  const auto sequence = ImageSequence::Open(video, 30.0);
  ASSERT_GT(sequence->size(), 0u);
  ASSERT_LT(sequence->size(), 10u);
  ASSERT_EQ(sequence->warnings().size(), 1u);
  EXPECT_EQ(sequence->warnings()[0],
            video + ": " + std::to_string(sequence->size()) + " of 10 announced frames could be read");
  ExpectFramesInOrder(*sequence, static_cast<int>(sequence->size()));
}

TEST(ImageSequence, ErrorsNameTheFileAndLine) {
  EXPECT_EQ(OpenError("/nonexistent/seq"), "/nonexistent/seq: no such file or folder");

  const fs::path empty = Folder("empty");
  EXPECT_EQ(OpenError(empty.string()), empty.string() + ": no images found (nor an images/ folder)");

  const fs::path empty_images = Folder("empty_images");
  fs::create_directories(empty_images / "images");
  EXPECT_EQ(OpenError(empty_images.string()), (empty_images / "images").string() + ": no images found");

  const fs::path count = Folder("count");
  WriteFrames(count / "images", 3);
  WriteText(count / "times.txt", "0.0\n0.1\n");
  EXPECT_EQ(OpenError(count.string()), (count / "times.txt").string() + ": 2 timestamps for 3 images in " +
                                           (count / "images").string());

  const fs::path malformed = Folder("malformed");
  WriteFrames(malformed / "images", 3);
  WriteText(malformed / "times.txt", "0.0\n# comment\n0.1x\n0.2\n");
  const fs::path not_finite = Folder("not_finite");
  WriteFrames(not_finite / "images", 2);
  WriteText(not_finite / "times.txt", "0.0\ninf\n");
  EXPECT_EQ(OpenError(not_finite.string()),
            (not_finite / "times.txt").string() + ": line 2: expected one timestamp in seconds, got 'inf'");
  EXPECT_EQ(OpenError(malformed.string()),
            (malformed / "times.txt").string() + ": line 3: expected one timestamp in seconds, got '0.1x'");

  const fs::path rgb = Folder("rgb_malformed");
  WriteFrames(rgb / "images", 2);
  WriteText(rgb / "rgb.txt", "0.0 images/000000.png\n0.1\n");
  EXPECT_EQ(OpenError(rgb.string()), (rgb / "rgb.txt").string() +
                                         ": line 2: expected 'timestamp image-path', got '0.1'");

  const fs::path not_video = Folder("not_video");
  WriteText(not_video / "clip.mp4", "this is not a video");
  EXPECT_EQ(OpenError((not_video / "clip.mp4").string()),
            (not_video / "clip.mp4").string() + ": cannot open as a video (unknown format or codec)");

  const fs::path single = Folder("single");
  WriteFrames(single, 1);
  EXPECT_EQ(OpenError((single / "000000.png").string()),
            (single / "000000.png").string() + ": is a single image; pass the folder that holds the images");

  EXPECT_EQ(OpenError(empty.string(), 0.0), empty.string() + ": fallback frame rate must be positive");
}

// Issue #20: frames as cameras deliver them. A frame whose timestamp repeats
// the previous frame's or goes back before it is skipped with one warning
// naming its line; a gap (dropped frames) is kept as it is.
TEST(ImageSequence, FramesOutOfTimeOrderAreSkippedWithAWarningNamingTheLine) {
  const fs::path folder = Folder("out_of_order");
  WriteFrames(folder / "images", 7);
  WriteText(folder / "times.txt", "# t\n0.0\n0.1\n0.1\n0.05\n0.2\n0.9\n1.0\n");
  const auto sequence = ImageSequence::Open(folder.string(), 30.0);
  const std::string times = (folder / "times.txt").string();
  ASSERT_EQ(sequence->size(), 5u);
  EXPECT_EQ(sequence->FramesOutOfOrder(), 2u);
  const std::vector<double> expected = {0.0, 0.1, 0.2, 0.9, 1.0};
  EXPECT_EQ(sequence->timestamps(), expected);
  const std::vector<int> images = {0, 1, 4, 5, 6};  // The frames of the lines kept.
  for (size_t i = 0; i < images.size(); ++i) {
    const ImageSequence::Frame frame = sequence->Read(i);
    ASSERT_TRUE(frame.ok()) << frame.error;
    EXPECT_EQ(FrameIndexOf(frame.image), images[i]) << i;
  }
  ASSERT_EQ(sequence->warnings().size(), 2u);
  EXPECT_EQ(sequence->warnings()[0], times + " line 4: timestamp 0.10000000000000001 repeats the previous frame's "
                                             "(0.10000000000000001, line 3); frame 000002.png skipped");
  EXPECT_EQ(sequence->warnings()[1], times + " line 5: timestamp 0.050000000000000003 goes back before the "
                                             "previous frame's (0.10000000000000001, line 3); frame 000003.png skipped");

  // rgb.txt the same way; past ten skipped frames, one line sums up the rest.
  const fs::path rgb = Folder("out_of_order_rgb");
  std::string listing = "5.0 a.png\n";
  for (int i = 0; i < 13; ++i) listing += "4.0 b.png\n";
  WriteText(rgb / "rgb.txt", listing + "6.0 c.png\n");
  const auto listed = ImageSequence::Open(rgb.string(), 30.0);
  ASSERT_EQ(listed->size(), 2u);
  EXPECT_EQ(listed->FrameName(1), (rgb / "c.png").string());
  EXPECT_EQ(listed->FramesOutOfOrder(), 13u);
  ASSERT_EQ(listed->warnings().size(), 11u);
  EXPECT_EQ(listed->warnings()[0], (rgb / "rgb.txt").string() +
                                       " line 2: timestamp 4 goes back before the previous frame's (5, line 1); "
                                       "frame b.png skipped");
  EXPECT_EQ(listed->warnings()[10], (rgb / "rgb.txt").string() +
                                        ": 3 more frames skipped whose timestamp is not after the previous "
                                        "frame's (lines 12 to 14)");
}

TEST(ImageSequence, OutOfRangeIndexThrows) {
  const fs::path folder = Folder("range");
  WriteFrames(folder / "images", 2);
  const auto sequence = ImageSequence::Open(folder.string(), 30.0);
  try {
    sequence->Read(2);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), folder.string() + ": frame 2 is out of range (2 frames)");
  }
}

}  // namespace
}  // namespace fwslam
