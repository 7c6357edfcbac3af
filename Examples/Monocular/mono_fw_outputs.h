#pragma once
// mono_fw's outputs beside the SLAM ones: the output folder's checks, the
// progress line, --save-frames, the report's script and reference, and the
// viewer's line of the end-of-run summary (the frame loop is in mono_fw.cc).

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "fwslam/core/error.h"
#include "fwslam/core/timer.h"
#include "fwslam/io/atomic_file.h"
#include "fwslam/preprocess/preprocessor.h"
#include "fwslam/slam/system.h"
#include "fwslam/viewer/viewer.h"

#include <opencv2/imgcodecs.hpp>

namespace fwslam::mono_fw {

constexpr double kProgressInterval_s = 0.1;  ///< Progress line refresh period, s.
constexpr double kProgressMsPerSecond = 1000.0;

/// Creates the output folder and proves it writable before any work is done.
void PrepareOutputFolder(const std::string& dir);
/// Proves at start-up that the map file can be written (its folder exists
/// and takes files), as the output folder is proved writable.
void PrepareMapFile(const std::string& path);
/// Removes the per-map trajectories an earlier run left in the output folder,
/// so that the folder shows this run's maps only.
void RemoveStaleMapTrajectories(const std::filesystem::path& dir);

/// One line rewritten in place on the terminal.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled) {}
  void Update(size_t done, size_t total, const System& system, double elapsed_s, bool force) {
    if (!enabled_ || (!force && last_.ElapsedMs() < kProgressInterval_s * kProgressMsPerSecond)) return;
    last_.Restart();
    const auto& frames = system.GetTrackedFrames();
    const size_t keyframes = frames.empty() ? 0 : frames.back().map_keyframes;
    const size_t points = frames.empty() ? 0 : frames.back().map_points;
    const double fps = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
    std::fprintf(stderr, "\rframe %zu/%zu  %5.1f FPS  %-15s  keyframes %zu  map points %zu   ", done, total,
                 fps, ToString(system.GetTrackingState()), keyframes, points);
    std::fflush(stderr);
    shown_ = true;
  }
  /// Ends the line so later output starts on a fresh one.
  void Finish() {
    if (shown_) std::fputc('\n', stderr);
    shown_ = false;
  }

 private:
  const bool enabled_;
  bool shown_ = false;
  Timer last_;
};

/// --save-frames: writes each preprocessed frame as DIR/frames/NNNNNN.png. A
/// write failure is reported once and ends the saving, not the run (the SLAM
/// outputs still matter more than the frames).
class FrameSaver {
 public:
  /// `pushed` maps push order to the sequence's frame numbers.
  FrameSaver(const std::filesystem::path& dir, const std::vector<size_t>& pushed) : dir_(dir), pushed_(pushed) {
    std::error_code error;
    std::filesystem::create_directories(dir_, error);
    if (error) ThrowInputError(dir_.string(), "cannot create the frames folder (" + error.message() + ")");
  }
  void operator()(const PreprocessedFrame& frame) {
    if (failed_) return;
    const size_t index = static_cast<size_t>(frame.index) < pushed_.size() ? pushed_[frame.index] : frame.index;
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu.png", index);
    const std::string path = (dir_ / name).string();
    // Encoded in memory, then written atomically like every output: a full
    // disk leaves no truncated frame behind.
    std::string problem;
    try {
      std::vector<uint8_t> png;
      if (cv::imencode(".png", frame.colour.empty() ? frame.grey : frame.colour, png)) {
        fwslam::WriteFileAtomically(path, {fwslam::ByteSpan{png.data(), png.size()}});
      } else {
        problem = path + ": cannot encode the frame";
      }
    } catch (const cv::Exception& e) {
      problem = path + ": cannot encode the frame (" + e.err + ")";
    } catch (const fwslam::Error& e) {
      problem = e.what();
    }
    if (!problem.empty()) {
      failed_ = true;
      std::cerr << "mono_fw: warning: " << problem << "; --save-frames stops here\n";
    }
  }
  bool Failed() const { return failed_; }

 private:
  const std::filesystem::path dir_;
  const std::vector<size_t>& pushed_;
  bool failed_ = false;
};

constexpr const char* kReportFrames = "report_frames";  ///< The report's frame pairs, in DIR.
constexpr const char* kPython = "/usr/bin/python3";      ///< Debian's, with numpy and matplotlib.

/// scripts/report.py of the source tree mono_fw was built from, or
/// $FWSLAM_REPORT_SCRIPT.
std::string ReportScript();
/// The sequence's own ground truth (or else GPS) for the report's ATE.
std::vector<std::string> ReportReference(const std::string& sequence);
/// The viewer's line of the end-of-run summary: what it sent and what it cost
/// the tracking thread per frame.
std::string FormatViewerStatistics(const ViewerStatistics& s);

}  // namespace fwslam::mono_fw
