// fw_bench_reloc: relocalization figures on a rendered sequence (not a test).
// Runs the System with the vocabulary and blacks out a stretch of
// --gap-frames frames every --gap-every frames (after a first --first-gap),
// so tracking is lost and relocalizes several times; prints the median and
// mean time of a successful relocalization by stage (query = frame BoW +
// database candidates + BoW matching, pnp = EPnP RANSAC, optimize =
// motion-only BA + projection searches, total) and of every attempt
// (including the failed ones on frames that match no mapped place; featureless
// black frames are no attempt), the number of
// relocalizations and how many frames after each gap tracking came back.
//
//   fw_synth --preset straight --seconds 10 --flap-hz 7.8:8.2 --seed 13 --out /tmp/flap8
//   fw_bench_reloc Vocabulary/fw_orb_vocab.bin /tmp/flap8 --gap-frames 20 --gap-every 60
//
// Options: --gap-frames N (20), --gap-every N (60), --first-gap N (90),
// --features N (ORBextractor.nFeatures), --no-frontend, --threaded.

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "fwslam/core/error.h"
#include "fwslam/io/image_sequence.h"
#include "fwslam/config/settings.h"
#include "fwslam/config/system_settings.h"
#include "fwslam/slam/system.h"

namespace {

void PrintStages(const char* title, const fwslam::StageStatistics& stats) {
  std::printf("%s (%zu):\n", title, stats.Count("total"));
  for (const std::string& stage : stats.Stages()) {
    std::printf("  %-9s median %7.2f ms  mean %7.2f ms\n", stage.c_str(), stats.Median(stage), stats.Mean(stage));
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> positional;
    int gap_frames = 20;
    int gap_every = 60;
    int first_gap = 90;
    int features = 0;
    bool frontend = true;
    bool deterministic = true;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      auto value = [&]() {
        if (i + 1 >= argc) throw fwslam::Error("fw_bench_reloc: " + arg + " needs a value");
        return std::stoi(argv[++i]);
      };
      if (arg == "--gap-frames")
        gap_frames = value();
      else if (arg == "--gap-every")
        gap_every = value();
      else if (arg == "--first-gap")
        first_gap = value();
      else if (arg == "--features")
        features = value();
      else if (arg == "--no-frontend")
        frontend = false;
      else if (arg == "--threaded")
        deterministic = false;
      else if (!arg.empty() && arg[0] != '-')
        positional.push_back(arg);
      else
        throw fwslam::Error("fw_bench_reloc: unknown option " + arg);
    }
    if (positional.size() != 2 || gap_frames <= 0 || gap_every <= gap_frames || first_gap < 0) {
      throw fwslam::Error(
          "usage: fw_bench_reloc VOCABULARY SEQUENCE [--gap-frames N] [--gap-every N > N] [--first-gap N] "
          "[--features N] [--no-frontend] [--threaded]");
    }
    const std::string& dir = positional[1];
    const fwslam::Settings settings = fwslam::LoadSettings(dir + "/camera.yaml");
    fwslam::SystemSettings system_settings = fwslam::ToSystemSettings(settings);
    if (features > 0) system_settings.orb.num_features = features;
    system_settings.system.deterministic = deterministic;
    system_settings.preprocess.stabilizer_enable = frontend;
    system_settings.preprocess.enhancer_enable = frontend;
    fwslam::ApplyDerivedOptions(&system_settings);  // After System.deterministic changed.

    const std::unique_ptr<fwslam::ImageSequence> sequence = fwslam::ImageSequence::Open(dir, settings.fps);
    fwslam::System system(positional[0], system_settings);
    auto in_gap = [&](int i) { return i >= first_gap && (i - first_gap) % gap_every < gap_frames; };
    std::vector<int> gap_ends;
    for (size_t i = 0; i < sequence->size(); ++i) {
      const int index = static_cast<int>(i);
      const fwslam::ImageSequence::Frame frame = sequence->Read(i);
      if (!frame.ok()) throw fwslam::Error(frame.error);
      const bool black = in_gap(index);
      if (!black && index > 0 && in_gap(index - 1)) gap_ends.push_back(index);
      system.TrackMonocular(black ? cv::Mat::zeros(frame.image.size(), frame.image.type()) : frame.image,
                            sequence->timestamp(i));
    }
    system.Shutdown();

    const fwslam::SystemSummary summary = system.Summary();
    const std::vector<fwslam::TrackedFrame>& frames = system.GetTrackedFrames();
    std::printf("%s: %zu frames, %zu gaps of %d black frames, %d relocalizations, %d initializations, %zu maps\n",
                dir.c_str(), frames.size(), gap_ends.size(), gap_frames, summary.relocalizations,
                summary.initializations, summary.maps);
    for (const int end : gap_ends) {
      int back = -1;
      for (const fwslam::TrackedFrame& frame : frames) {
        if (frame.index >= end && frame.T_c_w) {
          back = frame.index - end;
          break;
        }
      }
      std::printf("  gap ending at frame %d: tracked again %d frames later\n", end, back);
    }
    PrintStages("successful relocalizations", summary.relocalization_successes);
    PrintStages("all relocalization attempts", summary.relocalization_attempts);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
