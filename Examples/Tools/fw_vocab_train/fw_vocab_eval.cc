// fw_vocab_eval IMAGE_DIR VOCABULARY... [--features N] [--near A:B] [--far C]
//
// Place-recognition quality of vocabularies on one image sequence (e.g. a
// fw_synth rendering from a seed no vocabulary was trained on, of a path that
// does not revisit places). Frame pairs |i - j| in [A, B] overlap ("near"),
// pairs |i - j| >= C do not ("far"). Prints per vocabulary the median near and
// far scores, their ratio, the AUC P(score(near) > score(far)), and the
// fraction of frames whose best match (|i - j| >= A) is within B frames.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "bow/error.h"
#include "bow/opencv.h"
#include "bow/vocabulary.h"
#include "orb_settings.h"

namespace {

namespace fs = std::filesystem;

struct Arguments {
  std::string images;
  std::vector<std::string> vocabularies;
  int features = 1500;  // ORB features per frame, as a tracking frame would have
  long near_min = 2;    // frames; pairs closer than this are nearly identical images
  long near_max = 4;    // frames
  long far_min = 60;    // frames
};

const char kUsage[] = "usage: fw_vocab_eval IMAGE_DIR VOCABULARY... [--features N] [--near A:B] [--far C]";

Arguments Parse(int argc, char** argv) {
  Arguments args;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--features" || arg == "--near" || arg == "--far") && i + 1 < argc) {
      const std::string value = argv[++i];
      if (arg == "--features") {
        args.features = std::stoi(value);
      } else if (arg == "--far") {
        args.far_min = std::stol(value);
      } else {
        const size_t colon = value.find(':');
        if (colon == std::string::npos) throw bow::Error("--near: expected A:B, got '" + value + "'");
        args.near_min = std::stol(value.substr(0, colon));
        args.near_max = std::stol(value.substr(colon + 1));
      }
    } else if (arg.rfind("--", 0) == 0) {
      throw bow::Error("unknown option " + arg + "; " + kUsage);
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() < 2) throw bow::Error(kUsage);
  if (args.features < 1 || args.near_min < 1 || args.near_max < args.near_min || args.far_min <= args.near_max) {
    throw bow::Error("need --features >= 1 and 1 <= A <= B < C");
  }
  args.images = positional[0];
  args.vocabularies.assign(positional.begin() + 1, positional.end());
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments args = Parse(argc, argv);
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(args.images)) {
      if (entry.is_regular_file()) files.push_back(entry.path().string());
    }
    std::sort(files.begin(), files.end());
    if (static_cast<long>(files.size()) <= args.far_min) {
      throw bow::Error(args.images + ": " + std::to_string(files.size()) + " frames, need more than --far " +
                       std::to_string(args.far_min));
    }
    cv::Ptr<cv::ORB> orb = fw_vocab::CreateOrb(args.features);
    std::vector<cv::Mat> descriptors;
    for (const std::string& file : files) {
      const cv::Mat image = cv::imread(file, cv::IMREAD_GRAYSCALE);
      if (image.empty()) throw bow::Error(file + ": cannot read image");
      std::vector<cv::KeyPoint> keypoints;
      descriptors.emplace_back();
      orb->detectAndCompute(image, cv::noArray(), keypoints, descriptors.back());
    }
    std::printf("%s: %zu frames, near |i-j| in [%ld, %ld], far |i-j| >= %ld\n", args.images.c_str(), files.size(),
                args.near_min, args.near_max, args.far_min);
    for (const std::string& path : args.vocabularies) {
      const bow::Vocabulary vocabulary = bow::Vocabulary::Load(path);
      std::vector<bow::BowVector> vectors;
      for (const cv::Mat& d : descriptors) vectors.push_back(vocabulary.Transform(bow::ViewOf(d)));
      std::vector<double> near;
      std::vector<double> far;
      size_t best_is_near = 0;
      for (size_t i = 0; i < vectors.size(); ++i) {
        double best = -1.0;
        long best_gap = 0;
        for (size_t j = 0; j < vectors.size(); ++j) {
          const long gap = std::labs(static_cast<long>(i) - static_cast<long>(j));
          if (gap < args.near_min) continue;
          const double score = bow::Score(vectors[i], vectors[j]);
          if (gap <= args.near_max) near.push_back(score);
          if (gap >= args.far_min) far.push_back(score);
          if (score > best) {
            best = score;
            best_gap = gap;
          }
        }
        if (best_gap <= args.near_max) ++best_is_near;
      }
      std::sort(near.begin(), near.end());
      std::sort(far.begin(), far.end());
      double wins = 0.0;  // near scores above far ones, ties count half
      for (double s : near) {
        const auto range = std::equal_range(far.begin(), far.end(), s);
        wins += static_cast<double>(range.first - far.begin()) + 0.5 * static_cast<double>(range.second - range.first);
      }
      const double near_median = near[near.size() / 2];
      const double far_median = far[far.size() / 2];
      std::printf("%s: median near %.4f, far %.4f, ratio %.2f, AUC %.4f, best match near %.3f\n", path.c_str(),
                  near_median, far_median, far_median > 0 ? near_median / far_median : 0.0,
                  wins / (static_cast<double>(near.size()) * static_cast<double>(far.size())),
                  static_cast<double>(best_is_near) / static_cast<double>(vectors.size()));
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fw_vocab_eval: %s\n", e.what());
    return 1;
  }
}
