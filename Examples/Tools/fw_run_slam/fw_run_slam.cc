// fw_run_slam: runs the SLAM System over a sequence folder (images + times.txt
// and an ORB-SLAM3 settings file) and writes the frame and keyframe
// trajectories in TUM format. A stand-in until mono_fw exists.
//
//   fw_run_slam SEQUENCE [--settings FILE] [--out DIR] [--no-frontend]
//               [--no-stabilizer] [--deterministic] [--frames N]
//
// SEQUENCE/camera.yaml is the default settings file. Prints the median and
// mean time per stage and the tracked fraction.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "fwslam/core/error.h"
#include "fwslam/io/image_sequence.h"
#include "fwslam/io/settings.h"
#include "fwslam/io/system_settings.h"
#include "fwslam/slam/system.h"

namespace {

struct Arguments {
  std::string sequence;
  std::string settings;
  std::string out = ".";
  bool frontend = true;
  bool stabilizer = true;
  bool deterministic = false;
  long max_frames = -1;
};

Arguments Parse(int argc, char** argv) {
  Arguments args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw fwslam::Error("fw_run_slam: " + arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--settings")
      args.settings = value();
    else if (arg == "--out")
      args.out = value();
    else if (arg == "--no-frontend")
      args.frontend = false;
    else if (arg == "--no-stabilizer")
      args.stabilizer = false;
    else if (arg == "--deterministic")
      args.deterministic = true;
    else if (arg == "--frames")
      args.max_frames = std::stol(value());
    else if (!arg.empty() && arg[0] == '-')
      throw fwslam::Error("fw_run_slam: unknown option " + arg);
    else
      args.sequence = arg;
  }
  if (args.sequence.empty()) {
    throw fwslam::Error(
        "usage: fw_run_slam SEQUENCE [--settings FILE] [--out DIR] [--no-frontend] "
        "[--no-stabilizer] [--deterministic] [--frames N]");
  }
  if (args.settings.empty()) args.settings = args.sequence + "/camera.yaml";
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = Parse(argc, argv);
    const fwslam::Settings settings = fwslam::LoadSettings(args.settings);
    fwslam::SystemSettings system_settings = fwslam::ToSystemSettings(settings);
    system_settings.system.deterministic = system_settings.system.deterministic || args.deterministic;
    system_settings.preprocess.stabilizer_enable &= args.frontend && args.stabilizer;
    system_settings.preprocess.enhancer_enable &= args.frontend;

    const std::unique_ptr<fwslam::ImageSequence> sequence =
        fwslam::ImageSequence::Open(args.sequence, settings.fps);
    fwslam::System system("", system_settings);
    const size_t n = args.max_frames >= 0 ? std::min(sequence->size(), static_cast<size_t>(args.max_frames))
                                          : sequence->size();
    fwslam::Timer wall;
    for (size_t i = 0; i < n; ++i) {
      const fwslam::ImageSequence::Frame frame = sequence->Read(i);
      if (!frame.ok()) throw fwslam::Error(frame.error);
      system.TrackMonocular(settings.ToWorkingSize(frame.image), sequence->timestamp(i));
    }
    system.Shutdown();
    const double wall_s = wall.ElapsedMs() / 1000.0;
    std::filesystem::create_directories(args.out);
    system.SaveTrajectoryTUM(args.out + "/CameraTrajectory.txt");
    system.SaveKeyFrameTrajectoryTUM(args.out + "/KeyFrameTrajectory.txt");

    const fwslam::StageStatistics& stats = system.GetTracking().Statistics();
    for (const std::string& stage : stats.Stages()) {
      std::printf("tracking %-14s median %7.2f ms  mean %7.2f ms per frame\n", stage.c_str(),
                  stats.Median(stage), stats.Mean(stage));
    }
    const fwslam::StageStatistics mapping = system.GetLocalMapping().Statistics();
    for (const std::string& stage : mapping.Stages()) {
      std::printf("mapping  %-14s median %7.2f ms  mean %7.2f ms per keyframe\n", stage.c_str(),
                  mapping.Median(stage), mapping.Mean(stage));
    }
    const size_t tracked = system.GetTrajectory().size();
    std::printf(
        "frames %zu tracked %zu (%.1f %%) keyframes %zu maps %zu initializations %d first tracked %d "
        "wall %.1f s\n",
        n, tracked, 100.0 * static_cast<double>(tracked) / static_cast<double>(n),
        system.GetAtlas().ActiveMap()->NumKeyFrames(), system.GetAtlas().NumMaps(),
        system.GetTracking().NumInitializations(), system.GetTracking().FirstTrackedIndex(), wall_s);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
