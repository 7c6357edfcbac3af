// fw_stabilize SETTINGS SEQUENCE --out DIR [--save grey|colour|none] [--crop F]
//
// Runs the preprocessing front-end (stabilizer, then enhancer if enabled) of
// the settings file over a sequence and writes DIR/images/NNNNNN.png and
// DIR/stabilization.json: mean inter-frame PSNR before/after on a common
// central crop, flapping frequency over time, per-frame stage times. Prints a
// short before/after table. Errors: one line on stderr, exit code 1.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/io/image_sequence.h"
#include "fwslam/config/preprocess_settings.h"
#include "fwslam/config/settings.h"
#include "fwslam/preprocess/preprocessor.h"
#include "stabilization_report.h"

namespace fwslam {
namespace {

constexpr char kUsage[] =
    "usage: fw_stabilize SETTINGS SEQUENCE --out DIR [--save grey|colour|none] [--crop FRACTION]";

struct Options {
  std::string settings;
  std::string sequence;
  std::string out;
  std::string save = "grey";
  double crop = 0.6;
};

Options Parse(int argc, char** argv) {
  Options options;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw Error(std::string("fw_stabilize: ") + arg + " needs a value; " + kUsage);
      return argv[++i];
    };
    if (arg == "--out") {
      options.out = value();
    } else if (arg == "--save") {
      options.save = value();
      if (options.save != "grey" && options.save != "colour" && options.save != "none")
        throw Error("fw_stabilize: --save must be grey, colour or none");
    } else if (arg == "--crop") {
      const std::string text = value();
      try {
        options.crop = std::stod(text);
      } catch (const std::exception&) {
        options.crop = -1.0;
      }
      if (!(options.crop > 0.05 && options.crop <= 1.0))
        throw Error("fw_stabilize: --crop must be a fraction in (0.05, 1], got '" + text + "'");
    } else if (arg.rfind("--", 0) == 0) {
      throw Error("fw_stabilize: unknown option " + arg + "; " + kUsage);
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2 || options.out.empty()) throw Error(std::string("fw_stabilize: ") + kUsage);
  options.settings = positional[0];
  options.sequence = positional[1];
  return options;
}

int Run(const Options& options) {
  const Settings settings = LoadSettings(options.settings);
  for (const std::string& warning : settings.warnings) {
    if (warning.find("Stabilizer.") == std::string::npos && warning.find("Enhancer.") == std::string::npos)
      std::cerr << "warning: " << warning << "\n";
  }
  // The preprocess sections, read here so the tool does not depend on where
  // Settings keeps them.
  PreprocessorConfig config;
  {
    SettingsReader reader(options.settings);
    ReadPreprocessorConfig(reader, &config);
    reader.ThrowIfErrors();
  }
  config.keep_colour = options.save == "colour";
  const auto sequence = ImageSequence::Open(options.sequence, settings.fps);
  for (const std::string& warning : sequence->warnings()) std::cerr << "warning: " << warning << "\n";
  const std::filesystem::path out_dir(options.out);
  std::error_code error;
  std::filesystem::create_directories(out_dir / "images", error);
  if (error) ThrowInputError((out_dir / "images").string(), "cannot be created: " + error.message());

  Preprocessor preprocessor(config, *settings.camera, settings.fps);
  // "Before" is the plainly undistorted input, so the PSNR gain measures the
  // stabilization and not the lens.
  VirtualCameraWarper undistort(*settings.camera, config.stabilizer.warp);
  StabilizationReport report;
  report.settings_path = options.settings;
  report.sequence_path = options.sequence;
  report.crop_fraction = options.crop;
  InterFramePsnr before(options.crop), after(options.crop);

  auto consume = [&](const PreprocessedFrame& frame) {
    after.Add(frame.stabilized_grey);
    report.frames.push_back({frame.index, frame.timestamp, frame.diagnostics, frame.times});
    report.statistics.Add(frame.times);
    if (options.save == "none") return;
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", frame.index);
    const cv::Mat& image = options.save == "colour" && !frame.colour.empty() ? frame.colour : frame.grey;
    const std::string path = (out_dir / "images" / name).string();
    if (!cv::imwrite(path, image)) ThrowInputError(path, "cannot be written");
  };

  cv::Size first_size;
  for (size_t i = 0; i < sequence->size(); ++i) {
    ImageSequence::Frame frame = sequence->Read(i);
    if (!frame.ok()) throw Error(frame.error);
    if (i == 0) first_size = frame.image.size();
    if (frame.image.size() != first_size) {
      ThrowInputError(sequence->FrameName(i), "size " + std::to_string(frame.image.cols) + "x" +
                                                  std::to_string(frame.image.rows) + " differs from the first frame's " +
                                                  std::to_string(first_size.width) + "x" +
                                                  std::to_string(first_size.height));
    }
    cv::Mat image = settings.ToWorkingSize(frame.image);
    cv::Mat grey = image;
    if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    cv::Mat undistorted, mask;
    undistort.Warp(grey, Mat3::Identity(), &undistorted, &mask);
    before.Add(undistorted);
    if (auto out = preprocessor.Push(sequence->timestamp(i), image)) consume(*out);
  }
  for (const PreprocessedFrame& frame : preprocessor.Flush()) consume(frame);
  report.psnr_before_db = before.Mean();
  report.psnr_after_db = after.Mean();
  report.WriteJson((out_dir / "stabilization.json").string());
  std::cout << sequence->Describe() << "\n" << report.Table();
  return 0;
}

}  // namespace
}  // namespace fwslam

int main(int argc, char** argv) {
  try {
    return fwslam::Run(fwslam::Parse(argc, argv));
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
