#include "rendered_sequence.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "fwslam/core/error.h"

namespace fwslam {
namespace testing {
namespace {

std::vector<std::pair<double, SE3>> ReadTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) ThrowInputError(path, "cannot be opened");
  std::vector<std::pair<double, SE3>> poses;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double t, x, y, z, qx, qy, qz, qw;
    if (!(fields >> t >> x >> y >> z >> qx >> qy >> qz >> qw)) ThrowInputError(path, "bad line '" + line + "'");
    poses.emplace_back(t, MakeSE3(Quat(qw, qx, qy, qz), Vec3(x, y, z)));
  }
  return poses;
}

}  // namespace

RenderedSequence LoadRenderedSequence(const std::string& dir) {
  RenderedSequence seq;
  seq.dir = dir;
  const std::string camera_path = dir + "/camera.yaml";
  cv::FileStorage yaml(camera_path, cv::FileStorage::READ);
  if (!yaml.isOpened()) ThrowInputError(camera_path, "cannot be opened (was the sequence rendered?)");
  const PinholeIntrinsics K{yaml["Camera.fx"].real(), yaml["Camera.fy"].real(), yaml["Camera.cx"].real(),
                            yaml["Camera.cy"].real()};
  const PinholeRadTanCamera::Distortion d{yaml["Camera.k1"].real(), yaml["Camera.k2"].real(),
                                          yaml["Camera.p1"].real(), yaml["Camera.p2"].real(),
                                          yaml["Camera.k3"].real()};
  seq.camera = std::make_unique<PinholeRadTanCamera>(K, d, static_cast<int>(yaml["Camera.width"].real()),
                                                     static_cast<int>(yaml["Camera.height"].real()));
  seq.fps = yaml["Camera.fps"].real();
  const auto truth = ReadTum(dir + "/groundtruth.txt");
  const auto smooth = ReadTum(dir + "/groundtruth_smooth.txt");
  if (truth.size() != smooth.size()) ThrowInputError(dir + "/groundtruth_smooth.txt", "length differs from groundtruth.txt");
  for (size_t i = 0; i < truth.size(); ++i) {
    seq.times.push_back(truth[i].first);
    seq.T_w_c.push_back(truth[i].second);
    seq.T_w_c_smooth.push_back(smooth[i].second);
    char name[32];
    std::snprintf(name, sizeof(name), "/images/%06d.png", static_cast<int>(i));
    seq.image_paths.push_back(dir + name);
  }
  const std::string meta_path = dir + "/meta.json";
  cv::FileStorage meta(meta_path, cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
  if (!meta.isOpened()) ThrowInputError(meta_path, "cannot be opened");
  seq.jitter = static_cast<int>(meta["jitter_enabled"].real()) != 0;
  meta["flap_frequency_hz"] >> seq.flap_hz;
  if (seq.flap_hz.size() != seq.times.size()) ThrowInputError(meta_path, "flap_frequency_hz length differs from the frames");
  return seq;
}

}  // namespace testing
}  // namespace fwslam
