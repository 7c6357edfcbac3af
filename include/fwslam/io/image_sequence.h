#pragma once
// The frames of a run, with timestamps, from one of three sources:
// - a sequence folder (the project's data convention): images in images/
//   (or in the folder itself) sorted by name, with timestamps from times.txt
//   (one per line, seconds; '#' comments); else a TUM rgb.txt
//   (`timestamp images/NNNNNN.png` per line, '#' comments; the listed files
//   are the frames); else fallback_fps. Frames as cameras deliver them: a
//   frame whose timestamp repeats or goes back before the previous frame's
//   is skipped, with a warning naming its line (warnings(),
//   FramesOutOfOrder()); gaps (dropped frames) are kept as they are;
// - a plain folder of images (every file OpenCV reads by extension, sorted by
//   name), timestamps i / fallback_fps;
// - a video file (.mp4/.mov/.avi/.mkv/... through cv::VideoCapture, FFmpeg
//   backend when available), read sequentially, timestamps from the container
//   (CAP_PROP_POS_MSEC), else from its frame rate, else from fallback_fps.
//   Open decodes the whole file once to count the frames exactly.
//
// Problems with the sequence as a whole throw Error naming the file (and the
// line in a timestamps file). A frame that cannot be decoded is not fatal:
// Read returns the reason, naming the file, so the caller can report it and
// skip the frame. One thread reads a sequence at a time (Read is not const:
// a video has a read position).

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace fwslam {

class ImageSequence {
 public:
  enum class Source { kSequenceFolder, kImageFolder, kVideo };

  /// The outcome of reading one frame.
  struct Frame {
    cv::Mat image;       ///< CV_8UC1 (grey files) or CV_8UC3 BGR; empty on failure.
    std::string error;   ///< Empty on success, else one line naming the file.
    bool ok() const { return error.empty(); }
  };

  /// Opens `path` (a folder or a video file). fallback_fps (> 0, usually
  /// Camera.fps) times frames that come without timestamps. Throws Error on a
  /// missing path, an empty folder, a times.txt whose count differs from the
  /// images', a malformed timestamps file, an unreadable video.
  static std::unique_ptr<ImageSequence> Open(const std::string& path, double fallback_fps);

  virtual ~ImageSequence() = default;

  std::size_t size() const { return timestamps_.size(); }
  /// Seconds; strictly increasing with i.
  double timestamp(std::size_t i) const;
  const std::vector<double>& timestamps() const { return timestamps_; }

  /// Reads frame i (0 <= i < size(); throws Error otherwise). Videos are
  /// fastest read in order; going back re-opens the file.
  virtual Frame Read(std::size_t i) = 0;
  /// The file frame i comes from, or "video.mp4 frame i".
  virtual std::string FrameName(std::size_t i) const = 0;

  const std::string& path() const { return path_; }
  Source source() const { return source_; }
  /// One line, e.g. "seq: sequence folder, 300 frames, timestamps from seq/times.txt".
  std::string Describe() const;
  /// Things worth telling the user that do not stop the run, one line each.
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// Frames of the timestamps file skipped because their timestamp was not
  /// after the previous frame's (not counted in size()).
  std::size_t FramesOutOfOrder() const { return frames_out_of_order_; }

 protected:
  ImageSequence(std::string path, Source source) : path_(std::move(path)), source_(source) {}
  void CheckIndex(std::size_t i) const;

  std::string path_;
  Source source_;
  std::vector<double> timestamps_;
  std::string timestamp_origin_;  ///< Where timestamps came from, for Describe().
  std::vector<std::string> warnings_;
  std::size_t frames_out_of_order_ = 0;
};

/// Whether OpenCV's imread reads files with this name's extension (case-insensitive).
bool IsImageFileName(const std::string& name);
/// Whether the name has a video extension cv::VideoCapture usually opens.
bool IsVideoFileName(const std::string& name);

}  // namespace fwslam
