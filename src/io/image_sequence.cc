#include "fwslam/io/image_sequence.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "fwslam/core/error.h"
#include "fwslam/core/quoted.h"

namespace fwslam {
namespace {

namespace fs = std::filesystem;

// A times.txt line of only digits at or above this is in nanoseconds (EuRoC
// and ORB-SLAM3 timestamp files); as seconds it would be 31,700 years.
constexpr double kNanosecondsThreshold = 1e12;
constexpr double kSecondsPerNanosecond = 1e-9;
constexpr double kSecondsPerMillisecond = 1e-3;

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string Extension(const std::string& name) { return Lower(fs::path(name).extension().string()); }

std::string Number(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

std::string Trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const auto end = text.find_last_not_of(" \t\r\n");
  return text.substr(begin, end - begin + 1);
}

// Non-empty, non-comment lines of a text file with their 1-based numbers.
std::vector<std::pair<int, std::string>> ContentLines(const std::string& file) {
  std::ifstream in(file);
  if (!in) ThrowInputError(file, "cannot open");
  std::vector<std::pair<int, std::string>> lines;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string text = Trim(line);
    if (text.empty() || text[0] == '#') continue;
    lines.emplace_back(number, text);
  }
  return lines;
}

// A timestamp in seconds, or in nanoseconds when written as a large integer.
bool ParseTimestamp(const std::string& token, double* seconds) {
  std::istringstream in(token);
  double value = 0;
  if (!(in >> value) || !in.eof() || !std::isfinite(value)) return false;
  const bool integer = std::all_of(token.begin(), token.end(),
                                   [](unsigned char c) { return std::isdigit(c) != 0; });
  *seconds = integer && value >= kNanosecondsThreshold ? value * kSecondsPerNanosecond : value;
  return true;
}

// A camera that repeats or steps back its clock: warnings about more frames
// than this are summed up in one line.
constexpr size_t kMaxTimestampWarnings = 10;

// The frames of a timestamps file that go forward in time: a frame whose
// timestamp is not after the last kept frame's is skipped, with one warning
// naming its line. Returns the indices kept (the first frame always is).
std::vector<size_t> KeepIncreasing(const std::string& file, const std::vector<int>& line_numbers,
                                   const std::vector<double>& timestamps, const std::vector<std::string>& frames,
                                   std::vector<std::string>* warnings) {
  std::vector<size_t> kept;
  std::vector<int> skipped_lines;
  for (size_t i = 0; i < timestamps.size(); ++i) {
    if (kept.empty() || timestamps[i] > timestamps[kept.back()]) {
      kept.push_back(i);
      continue;
    }
    skipped_lines.push_back(line_numbers[i]);
    if (skipped_lines.size() > kMaxTimestampWarnings) continue;
    const size_t previous = kept.back();
    warnings->push_back(file + " line " + std::to_string(line_numbers[i]) + ": timestamp " +
                        Number(timestamps[i]) +
                        (timestamps[i] == timestamps[previous] ? " repeats" : " goes back before") +
                        " the previous frame's (" + Number(timestamps[previous]) + ", line " +
                        std::to_string(line_numbers[previous]) + "); frame " +
                        Quoted(fs::path(frames[i]).filename().string()) + " skipped");
  }
  if (skipped_lines.size() > kMaxTimestampWarnings) {
    warnings->push_back(file + ": " + std::to_string(skipped_lines.size() - kMaxTimestampWarnings) +
                        " more frames skipped whose timestamp is not after the previous frame's (lines " +
                        std::to_string(skipped_lines[kMaxTimestampWarnings]) + " to " +
                        std::to_string(skipped_lines.back()) + ")");
  }
  return kept;
}

template <typename T>
std::vector<T> Select(const std::vector<T>& values, const std::vector<size_t>& indices) {
  std::vector<T> selected;
  selected.reserve(indices.size());
  for (const size_t i : indices) selected.push_back(values[i]);
  return selected;
}

struct TimestampLines {
  std::vector<double> timestamps;
  std::vector<int> line_numbers;
};

TimestampLines ReadTimesFile(const std::string& file) {
  TimestampLines read;
  for (const auto& [number, text] : ContentLines(file)) {
    double seconds = 0;
    if (!ParseTimestamp(text, &seconds)) {
      ThrowInputError(file, "line " + std::to_string(number) +
                                ": expected one timestamp in seconds, got '" + Quoted(text) + "'");
    }
    read.timestamps.push_back(seconds);
    read.line_numbers.push_back(number);
  }
  return read;
}

// TUM rgb.txt: "timestamp path" with the path relative to the folder.
void ReadRgbFile(const std::string& file, const fs::path& folder, TimestampLines* read,
                 std::vector<std::string>* images) {
  for (const auto& [number, text] : ContentLines(file)) {
    std::istringstream in(text);
    std::string stamp, image, extra;
    double seconds = 0;
    if (!(in >> stamp >> image) || (in >> extra) || !ParseTimestamp(stamp, &seconds)) {
      ThrowInputError(file, "line " + std::to_string(number) +
                                ": expected 'timestamp image-path', got '" + Quoted(text) + "'");
    }
    read->timestamps.push_back(seconds);
    images->push_back((folder / image).string());
    read->line_numbers.push_back(number);
  }
  if (read->timestamps.empty()) ThrowInputError(file, "lists no images");
}

std::vector<std::string> ListImages(const fs::path& folder) {
  std::vector<std::string> images;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && IsImageFileName(entry.path().filename().string())) {
      images.push_back(entry.path().string());
    }
  }
  std::sort(images.begin(), images.end());
  return images;
}

std::vector<double> EvenTimestamps(size_t count, double fps) {
  std::vector<double> timestamps(count);
  for (size_t i = 0; i < count; ++i) timestamps[i] = static_cast<double>(i) / fps;
  return timestamps;
}

std::string FpsText(double fps) {
  std::ostringstream out;
  out << fps << " fps";
  return out.str();
}

// Frames stored as image files.
class FileSequence final : public ImageSequence {
 public:
  FileSequence(const std::string& path, Source source, std::vector<std::string> files,
               std::vector<double> timestamps, std::string timestamp_origin)
      : ImageSequence(path, source), files_(std::move(files)) {
    timestamps_ = std::move(timestamps);
    timestamp_origin_ = std::move(timestamp_origin);
  }

  Frame Read(std::size_t i) override {
    CheckIndex(i);
    const std::string& file = files_[i];
    std::error_code error;
    if (!fs::is_regular_file(file, error)) return {cv::Mat(), file + ": image file is missing"};
    cv::Mat image;
    try {
      image = cv::imread(file, cv::IMREAD_ANYCOLOR);
    } catch (const cv::Exception& e) {
      return {cv::Mat(), file + ": cannot decode image (" + e.msg + ")"};
    }
    if (image.empty()) {
      return {cv::Mat(), file + ": cannot decode image (corrupt or unsupported format)"};
    }
    return {image, ""};
  }

  std::string FrameName(std::size_t i) const override {
    CheckIndex(i);
    return files_[i];
  }

  /// The frames KeepIncreasing dropped and its warnings.
  void ReportOutOfOrder(size_t frames, std::vector<std::string> warnings) {
    frames_out_of_order_ = frames;
    warnings_ = std::move(warnings);
  }

 private:
  std::vector<std::string> files_;
};

// Frames decoded from a video file. Open runs through the file once to count
// the frames and collect their timestamps (CAP_PROP_FRAME_COUNT is an
// estimate for many containers), then reads sequentially. If grab() fails
// before the end, the sequence ends there: OpenCV cannot tell a damaged frame
// from the end of the file. A warning then compares with the announced count.
class VideoSequence final : public ImageSequence {
 public:
  VideoSequence(const std::string& path, double fallback_fps) : ImageSequence(path, Source::kVideo) {
    Reopen();
    std::vector<double> container_ms;
    while (capture_.grab()) container_ms.push_back(capture_.get(cv::CAP_PROP_POS_MSEC));
    if (container_ms.empty()) ThrowInputError(path, "video has no frames");
    const double announced = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    if (announced > static_cast<double>(container_ms.size())) {
      warnings_.push_back(path + ": " + std::to_string(container_ms.size()) + " of " +
                          std::to_string(std::lround(announced)) +
                          " announced frames could be read");
    }
    bool increasing = true;
    for (size_t i = 1; i < container_ms.size(); ++i) {
      increasing = increasing && container_ms[i] > container_ms[i - 1];
    }
    if (increasing && container_ms.size() > 1) {
      for (double ms : container_ms) timestamps_.push_back(ms * kSecondsPerMillisecond);
      timestamp_origin_ = "the video container";
    } else {
      const double container_fps = capture_.get(cv::CAP_PROP_FPS);
      const double fps = container_fps > 0 ? container_fps : fallback_fps;
      timestamps_ = EvenTimestamps(container_ms.size(), fps);
      timestamp_origin_ = container_fps > 0 ? "the video frame rate (" + FpsText(fps) + ")"
                                            : "the fallback frame rate (" + FpsText(fps) + ")";
      if (container_ms.size() > 1) {
        warnings_.push_back(path + ": container timestamps are not increasing, using " +
                            timestamp_origin_);
      }
    }
    Reopen();
  }

  Frame Read(std::size_t i) override {
    CheckIndex(i);
    if (i < next_) {
      try {
        Reopen();
      } catch (const Error& e) {
        return {cv::Mat(), e.what()};
      }
    }
    while (next_ < i) {
      if (!capture_.grab()) return {cv::Mat(), FrameName(i) + ": cannot seek to the frame"};
      ++next_;
    }
    cv::Mat image;
    const bool decoded = capture_.read(image);
    ++next_;
    if (!decoded || image.empty()) return {cv::Mat(), FrameName(i) + ": cannot decode the frame"};
    return {image, ""};
  }

  std::string FrameName(std::size_t i) const override {
    CheckIndex(i);
    return path_ + " frame " + std::to_string(i);
  }

 private:
  // FFmpeg when OpenCV has it: the other backends (GStreamer) accept fewer
  // files and flood stderr when they fail on one they cannot read.
  void Reopen() {
    capture_.release();
    const int backend =
        cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY;
    if (!capture_.open(path_, backend) || !capture_.isOpened()) {
      ThrowInputError(path_, "cannot open as a video (unknown format or codec)");
    }
    next_ = 0;
  }

  cv::VideoCapture capture_;
  std::size_t next_ = 0;  ///< Index of the frame the next read() returns.
};

std::unique_ptr<ImageSequence> OpenFolder(const fs::path& folder, double fallback_fps) {
  const std::string name = folder.string();
  const fs::path images_dir = fs::is_directory(folder / "images") ? folder / "images" : folder;
  const fs::path times = folder / "times.txt";
  const fs::path rgb = folder / "rgb.txt";
  const bool sequence_folder = images_dir != folder || fs::exists(times) || fs::exists(rgb);
  const auto source = sequence_folder ? ImageSequence::Source::kSequenceFolder
                                      : ImageSequence::Source::kImageFolder;

  // Only the frames that go forward in time; the others are reported.
  const auto in_time_order = [&](const std::string& file, const std::vector<std::string>& files,
                                 const TimestampLines& read) -> std::unique_ptr<ImageSequence> {
    std::vector<std::string> warnings;
    const std::vector<size_t> kept = KeepIncreasing(file, read.line_numbers, read.timestamps, files, &warnings);
    auto sequence =
        std::make_unique<FileSequence>(name, source, Select(files, kept), Select(read.timestamps, kept), file);
    sequence->ReportOutOfOrder(read.timestamps.size() - kept.size(), std::move(warnings));
    return sequence;
  };
  if (!fs::exists(times) && fs::exists(rgb)) {
    TimestampLines read;
    std::vector<std::string> files;
    ReadRgbFile(rgb.string(), folder, &read, &files);
    return in_time_order(rgb.string(), files, read);
  }
  std::vector<std::string> files = ListImages(images_dir);
  if (files.empty()) {
    ThrowInputError(images_dir.string(), sequence_folder ? "no images found"
                                                         : "no images found (nor an images/ folder)");
  }
  if (fs::exists(times)) {
    const TimestampLines read = ReadTimesFile(times.string());
    if (read.timestamps.size() != files.size()) {
      ThrowInputError(times.string(), std::to_string(read.timestamps.size()) + " timestamps for " +
                                          std::to_string(files.size()) + " images in " +
                                          images_dir.string());
    }
    return in_time_order(times.string(), files, read);
  }
  std::vector<double> timestamps = EvenTimestamps(files.size(), fallback_fps);
  return std::make_unique<FileSequence>(name, source, std::move(files), std::move(timestamps),
                                        "the fallback frame rate (" + FpsText(fallback_fps) + ")");
}

}  // namespace

bool IsImageFileName(const std::string& name) {
  // The formats Debian's OpenCV 4.6 imgcodecs decodes.
  static const std::set<std::string> kExtensions = {
      ".png", ".jpg",  ".jpeg", ".jpe", ".bmp", ".dib", ".tif", ".tiff", ".pgm", ".ppm", ".pbm",
      ".pnm", ".pxm", ".pfm",  ".webp", ".jp2", ".sr",  ".ras", ".exr",  ".hdr", ".pic"};
  return kExtensions.count(Extension(name)) > 0;
}

bool IsVideoFileName(const std::string& name) {
  static const std::set<std::string> kExtensions = {".mp4", ".mov", ".avi", ".mkv", ".m4v",
                                                    ".webm", ".mpg", ".mpeg", ".wmv", ".flv"};
  return kExtensions.count(Extension(name)) > 0;
}

std::unique_ptr<ImageSequence> ImageSequence::Open(const std::string& path, double fallback_fps) {
  if (!(fallback_fps > 0)) ThrowInputError(path, "fallback frame rate must be positive");
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error || !fs::exists(status)) ThrowInputError(path, "no such file or folder");
  if (fs::is_directory(status)) return OpenFolder(fs::path(path), fallback_fps);
  if (IsImageFileName(path)) {
    ThrowInputError(path, "is a single image; pass the folder that holds the images");
  }
  return std::make_unique<VideoSequence>(path, fallback_fps);
}

double ImageSequence::timestamp(std::size_t i) const {
  CheckIndex(i);
  return timestamps_[i];
}

void ImageSequence::CheckIndex(std::size_t i) const {
  if (i >= timestamps_.size()) {
    ThrowInputError(path_, "frame " + std::to_string(i) + " is out of range (" +
                               std::to_string(timestamps_.size()) + " frames)");
  }
}

std::string ImageSequence::Describe() const {
  static const char* const kSourceNames[] = {"sequence folder", "image folder", "video"};
  return path_ + ": " + kSourceNames[static_cast<int>(source_)] + ", " + std::to_string(size()) +
         " frames, timestamps from " + timestamp_origin_;
}

}  // namespace fwslam
