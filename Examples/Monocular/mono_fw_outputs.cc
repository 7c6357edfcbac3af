#include "mono_fw_outputs.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include "fwslam/core/error.h"

namespace fwslam::mono_fw {

namespace fs = std::filesystem;

/// Creates the output folder and proves it writable before any work is done.
void PrepareOutputFolder(const std::string& dir) {
  std::error_code error;
  if (fs::exists(dir, error) && !fs::is_directory(dir, error)) {
    ThrowInputError(dir, "output path is not a folder");
  }
  fs::create_directories(dir, error);
  if (error) ThrowInputError(dir, "cannot create the output folder (" + error.message() + ")");
  const fs::path probe = fs::path(dir) / ".mono_fw_write_test";
  {
    std::ofstream out(probe);
    if (!out || !(out << "x") || !out.flush()) {
      ThrowInputError(dir, "output folder is not writable");
    }
  }
  fs::remove(probe, error);
}

/// Proves at start-up that the map file can be written (its folder exists
/// and takes files), as the output folder is proved writable.
void PrepareMapFile(const std::string& path) {
  const std::string probe = path + ".tmp";
  {
    std::ofstream out(probe, std::ios::binary);
    if (!out || !(out << "x") || !out.flush()) ThrowInputError(path, "the map file cannot be written");
  }
  std::error_code error;
  fs::remove(probe, error);
}

/// Removes the per-map trajectories an earlier run left in the output folder,
/// so that the folder shows this run's maps only.
void RemoveStaleMapTrajectories(const fs::path& dir) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    const bool ours = name.rfind("CameraTrajectory_map", 0) == 0 || name.rfind("KeyFrameTrajectory_map", 0) == 0;
    if (ours && entry.path().extension() == ".txt") fs::remove(entry.path(), error);
  }
}

/// scripts/report.py of the source tree mono_fw was built from, or
/// $FWSLAM_REPORT_SCRIPT.
std::string ReportScript() {
  const char* script = std::getenv("FWSLAM_REPORT_SCRIPT");
  return script && *script ? script : FWSLAM_REPORT_SCRIPT;
}

/// The sequence's own ground truth (or else GPS) for the report's ATE.
std::vector<std::string> ReportReference(const std::string& sequence) {
  std::error_code error;
  const fs::path dir(sequence);
  if (fs::is_regular_file(dir / "groundtruth.txt", error)) return {"--gt", (dir / "groundtruth.txt").string()};
  if (fs::is_regular_file(dir / "gps.csv", error)) {
    std::vector<std::string> args = {"--gps", (dir / "gps.csv").string()};
    // fw_geodetic beside this executable turns GPS into metres.
    const fs::path tool = fs::read_symlink("/proc/self/exe", error).parent_path() / "fw_geodetic";
    if (!error && fs::exists(tool, error)) args.insert(args.end(), {"--geodetic-tool", tool.string()});
    return args;
  }
  return {};
}

/// The viewer's line of the end-of-run summary: what it sent and what it cost
/// the tracking thread per frame.
std::string FormatViewerStatistics(const ViewerStatistics& s) {
  char line[480];
  const StageStatistics& caller = s.caller;
  const StageStatistics& producer = s.producer;
  std::snprintf(line, sizeof(line),
                "viewer      %zu frame and %zu map messages sent (%zu due frames dropped); tracking thread %.3f ms per frame (median; "
                "with a page open: median %.3f, mean %.3f ms over %zu frames, of which System::Summary() %.3f ms "
                "twice a second); viewer thread %.2f ms per frame message, %.2f ms per map message (medians)\n",
                s.frames_sent, s.maps_sent, s.frames_dropped, caller.Median("observe"), caller.Median("observe_open"),
                caller.Mean("observe_open"), caller.Count("observe_open"), caller.Median("summary"),
                producer.Median("frame"),
                producer.Median("map"));
  return line;
}

}  // namespace fwslam::mono_fw
