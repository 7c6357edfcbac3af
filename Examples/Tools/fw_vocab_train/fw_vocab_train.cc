// fw_vocab_train IMAGE_DIR... --out FILE [--k K] [--levels L] [--features N]
//                [--seed S] [--max-images M] [--max-side PX] [--text FILE]
//
// Trains a bow::Vocabulary on the ORB descriptors of every image found under
// the given folders (recursively; plain image files may be given too). Each
// folder's files are sorted byte-wise and extraction is single-threaded, so the
// same inputs (in the same order) and options reproduce the file bit for bit.
//
// Features: OpenCV ORB with the project's ORBextractor settings (orb_settings.h).

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bow/error.h"
#include "bow/opencv.h"
#include "bow/vocabulary.h"
#include "orb_settings.h"

namespace {

namespace fs = std::filesystem;

struct Arguments {
  std::vector<std::string> inputs;
  std::string out;
  std::string text;  // optional text export
  bow::TrainingOptions training;
  int features = 1000;   // ORB features per image
  size_t max_images = 0;  // 0: all images found
  int max_side = 0;       // px; larger images are downscaled (INTER_AREA) first; 0: native size
};

const char kUsage[] =
    "usage: fw_vocab_train IMAGE_DIR... --out FILE [--k K] [--levels L] [--features N] [--seed S] "
    "[--max-images M] [--max-side PX] [--text FILE]";

long ParseInteger(const std::string& option, const std::string& value, long min, long max) {
  size_t used = 0;
  long parsed = 0;
  try {
    parsed = std::stol(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || value.empty()) throw bow::Error(option + ": not an integer: '" + value + "'");
  if (parsed < min || parsed > max) {
    throw bow::Error(option + ": " + value + " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return parsed;
}

Arguments Parse(int argc, char** argv) {
  Arguments args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw bow::Error(arg + ": missing value");
      return argv[++i];
    };
    if (arg == "--out") {
      args.out = value();
    } else if (arg == "--text") {
      args.text = value();
    } else if (arg == "--k") {
      args.training.branching = static_cast<int>(ParseInteger(arg, value(), 2, 255));
    } else if (arg == "--levels") {
      args.training.levels = static_cast<int>(ParseInteger(arg, value(), 1, 16));
    } else if (arg == "--features") {
      args.features = static_cast<int>(ParseInteger(arg, value(), 1, 1000000));
    } else if (arg == "--seed") {
      args.training.seed = static_cast<uint64_t>(ParseInteger(arg, value(), 0, 2147483647L));
    } else if (arg == "--max-images") {
      args.max_images = static_cast<size_t>(ParseInteger(arg, value(), 0, 100000000L));
    } else if (arg == "--max-side") {
      args.max_side = static_cast<int>(ParseInteger(arg, value(), 0, 1000000));
    } else if (arg == "-h" || arg == "--help") {
      throw bow::Error(kUsage);
    } else if (arg.rfind("--", 0) == 0) {
      throw bow::Error("unknown option " + arg + "; " + kUsage);
    } else {
      args.inputs.push_back(arg);
    }
  }
  if (args.inputs.empty() || args.out.empty()) throw bow::Error(kUsage);
  args.training.Check();
  return args;
}

bool IsImage(const fs::path& path) {
  static const std::set<std::string> kExtensions = {".png", ".jpg", ".jpeg", ".bmp", ".pgm", ".ppm",
                                                    ".tif", ".tiff", ".webp"};
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return kExtensions.count(ext) > 0;
}

// The images under each input in the order the inputs are given, those of one
// folder sorted byte-wise by their path relative to it, so the list (and the
// trained file) does not depend on where the folders are. A file reached twice
// (symbolic links, common in wallpaper packages, or overlapping inputs) counts
// once, at its first place.
std::vector<std::string> ListImages(const std::vector<std::string>& inputs) {
  std::vector<std::string> images;
  std::set<std::string> seen;  // canonical paths
  auto add = [&](const fs::path& path) {
    if (seen.insert(fs::canonical(path).string()).second) images.push_back(path.string());
  };
  for (const std::string& input : inputs) {
    const fs::path root(input);
    if (fs::is_regular_file(root)) {
      add(root);
      continue;
    }
    if (!fs::is_directory(root)) throw bow::Error(input + ": no such file or directory");
    std::vector<std::string> relative;
    for (const auto& entry : fs::recursive_directory_iterator(root, fs::directory_options::follow_directory_symlink)) {
      if (entry.is_regular_file() && IsImage(entry.path())) {
        relative.push_back(entry.path().lexically_relative(root).generic_string());
      }
    }
    std::sort(relative.begin(), relative.end());
    for (const std::string& path : relative) add(root / path);
  }
  return images;
}

// One-line progress bar on stderr, redrawn only when the shown value changes
// and only when stderr is a terminal (logs stay clean).
class ProgressBar {
 public:
  explicit ProgressBar(std::string label) : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) != 0) {}
  ~ProgressBar() { Finish(); }
  void Update(double fraction, const std::string& detail = "") {
    if (!enabled_) return;
    const int permille = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 1000.0);
    if (permille == shown_ && detail == detail_) return;
    shown_ = permille;
    detail_ = detail;
    constexpr int kWidth = 40;
    const int filled = permille * kWidth / 1000;
    std::fprintf(stderr, "\r%-10s [%s%s] %5.1f%% %s\x1b[K", label_.c_str(), std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(), permille / 10.0, detail.c_str());
    std::fflush(stderr);
  }
  void Finish() {
    if (enabled_ && shown_ >= 0) std::fputc('\n', stderr);
    shown_ = -1;
  }

 private:
  std::string label_;
  bool enabled_;
  int shown_ = -1;
  std::string detail_;
};

cv::Mat Descriptors(const std::string& path, const Arguments& args, cv::ORB& orb) {
  cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw bow::Error(path + ": cannot read image");
  const int side = std::max(image.cols, image.rows);
  if (args.max_side > 0 && side > args.max_side) {
    const double scale = static_cast<double>(args.max_side) / side;
    cv::resize(image, image, cv::Size(), scale, scale, cv::INTER_AREA);
  }
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  orb.detectAndCompute(image, cv::noArray(), keypoints, descriptors);
  return descriptors;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = Parse(argc, argv);
    // Single-threaded OpenCV: identical descriptors run to run.
    cv::setNumThreads(1);
    std::vector<std::string> images = ListImages(args.inputs);
    if (args.max_images > 0 && images.size() > args.max_images) images.resize(args.max_images);
    if (images.size() < 2) throw bow::Error("need at least 2 images, found " + std::to_string(images.size()));

    const auto start = std::chrono::steady_clock::now();
    cv::Ptr<cv::ORB> orb = fw_vocab::CreateOrb(args.features);
    std::vector<cv::Mat> descriptors;
    size_t total = 0;
    {
      ProgressBar bar("features");
      for (size_t i = 0; i < images.size(); ++i) {
        bar.Update(static_cast<double>(i) / images.size(), std::to_string(i) + "/" + std::to_string(images.size()));
        descriptors.push_back(Descriptors(images[i], args, *orb));
        total += static_cast<size_t>(descriptors.back().rows);
      }
      bar.Update(1.0, std::to_string(images.size()) + "/" + std::to_string(images.size()));
    }
    std::fprintf(stderr, "fw_vocab_train: %zu images, %zu descriptors (%.1f s)\n", images.size(), total,
                 Seconds(start));

    std::vector<bow::DescriptorView> views;
    for (const cv::Mat& d : descriptors) views.push_back(bow::ViewOf(d));
    bow::TrainingOptions training = args.training;
    const auto train_start = std::chrono::steady_clock::now();
    bow::Vocabulary vocabulary;
    {
      ProgressBar bar("training");
      training.progress = [&bar](double fraction) { bar.Update(fraction); };
      vocabulary = bow::Vocabulary::Train(views, training);
    }
    vocabulary.Save(args.out);
    if (!args.text.empty()) vocabulary.SaveText(args.text);
    std::fprintf(stderr, "fw_vocab_train: k %d, L %d: %zu nodes, %zu words (%.1f s) -> %s\n",
                 vocabulary.branching(), vocabulary.levels(), vocabulary.node_count(), vocabulary.word_count(),
                 Seconds(train_start), args.out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fw_vocab_train: %s\n", e.what());
    return 1;
  }
}
