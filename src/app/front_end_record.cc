#include "fwslam/app/front_end_record.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "fwslam/preprocess/virtual_camera_warper.h"

namespace fwslam {
namespace {

/// PSNR of identical 8-bit images is infinite; fw_stabilize caps it here too.
constexpr double kMaxPsnrDb = 100.0;

}  // namespace

double InterFramePsnrDb(const cv::Mat& previous, const cv::Mat& current) {
  return std::min(kMaxPsnrDb, cv::PSNR(previous, current));
}

FrontEndRecorder::FrontEndRecorder(const CameraModel& camera, bool undistort_before, const Options& options)
    : options_(options), undistort_before_(undistort_before) {
  if (undistort_before_) {
    // Built once: the warper would rebuild its maps on every call.
    const VirtualCameraWarper warper(camera, VirtualCameraWarperConfig{});
    cv::Mat mask;
    warper.BuildMaps(Mat3::Identity(), &undistort_x_, &undistort_y_, &mask);
  }
}

cv::Mat FrontEndRecorder::PsnrCrop(const cv::Mat& image, bool undistort) const {
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  if (undistort) {
    cv::Mat undistorted;
    cv::remap(grey, undistorted, undistort_x_, undistort_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    grey = undistorted;
  }
  const cv::Size s = grey.size();
  const double f = options_.crop_fraction;
  const cv::Rect crop(static_cast<int>(s.width * (1 - f) / 2), static_cast<int>(s.height * (1 - f) / 2),
                      static_cast<int>(s.width * f), static_cast<int>(s.height * f));
  return grey(crop).clone();
}

bool FrontEndRecorder::Kept(int index) const {
  return std::find(options_.pair_frames.begin(), options_.pair_frames.end(), index) != options_.pair_frames.end();
}

void FrontEndRecorder::OnInput(int index, const cv::Mat& image) {
  if (Kept(index)) pairs_.push_back({index, image.clone(), cv::Mat()});
  const int every = options_.psnr_every;
  if (every <= 0) return;
  const int phase = index % every;
  if (phase != every - 1 && phase != 0) return;
  cv::Mat crop = PsnrCrop(image, undistort_before_);
  if (phase == 0 && raw_previous_index_ == index - 1 && crop.size() == raw_previous_.size()) {
    raw_psnr_.emplace_back(index, InterFramePsnrDb(raw_previous_, crop));
  }
  raw_previous_ = crop;
  raw_previous_index_ = index;
}

void FrontEndRecorder::OnPreprocessed(const PreprocessedFrame& frame) {
  FrontEndSample sample;
  sample.index = frame.index;
  const StabilizerDiagnostics& d = frame.diagnostics;
  sample.correction_rad = d.correction_rad;
  sample.R_virtual_real = frame.R_virtual_real;
  sample.R_cur_prev = d.R_cur_prev;
  sample.rotation_valid = d.rotation_valid;
  sample.cutoff_hz = d.cutoff_hz;
  for (auto it = raw_psnr_.begin(); it != raw_psnr_.end();) {
    if (it->first == frame.index) sample.psnr_raw_db = it->second;
    it = it->first <= frame.index ? raw_psnr_.erase(it) : it + 1;
  }
  const int every = options_.psnr_every;
  const int phase = every > 0 ? frame.index % every : -1;
  if (phase == every - 1 || phase == 0) {
    cv::Mat crop = PsnrCrop(frame.stabilized_grey, false);
    if (phase == 0 && stabilized_previous_index_ == frame.index - 1 && crop.size() == stabilized_previous_.size()) {
      sample.psnr_stabilized_db = InterFramePsnrDb(stabilized_previous_, crop);
    }
    stabilized_previous_ = crop;
    stabilized_previous_index_ = frame.index;
  }
  for (FramePair& pair : pairs_) {
    if (pair.index == frame.index) pair.front_end = (frame.colour.empty() ? frame.grey : frame.colour).clone();
  }
  samples_.push_back(sample);
}

std::vector<FramePair> FrontEndRecorder::Pairs() const {
  std::vector<FramePair> complete;
  for (const FramePair& pair : pairs_) {
    if (!pair.raw.empty() && !pair.front_end.empty()) complete.push_back(pair);
  }
  return complete;
}

}  // namespace fwslam
