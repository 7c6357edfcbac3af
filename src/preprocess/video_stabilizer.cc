#include "fwslam/preprocess/video_stabilizer.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "fwslam/core/error.h"
#include "fwslam/preprocess/path_filter.h"

namespace fwslam {
namespace {

// Grey-level mean and std the flow image is normalised to (mid-grey, wide
// but rarely clipped).
constexpr double kFlowTargetMean = 128.0;
constexpr double kFlowTargetStd = 40.0;
constexpr int kMinFlowHeightPx = 8;      // Keeps extreme aspect ratios usable by Farneback.
constexpr int kMinPathWindowFrames = 4;  // Path filter window floor (very low fps).

// Bilinear sample of a CV_32FC2 flow field; false outside it.
bool SampleFlow(const cv::Mat& flow, const cv::Point2f& p, cv::Point2f* out) {
  if (p.x < 0 || p.y < 0 || p.x > flow.cols - 1 || p.y > flow.rows - 1) return false;
  const int x0 = std::min(static_cast<int>(p.x), flow.cols - 2);
  const int y0 = std::min(static_cast<int>(p.y), flow.rows - 2);
  const float fx = p.x - x0, fy = p.y - y0;
  const cv::Vec2f a = flow.at<cv::Vec2f>(y0, x0), b = flow.at<cv::Vec2f>(y0, x0 + 1);
  const cv::Vec2f c = flow.at<cv::Vec2f>(y0 + 1, x0), d = flow.at<cv::Vec2f>(y0 + 1, x0 + 1);
  const cv::Vec2f v = (1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * c + fx * d);
  *out = cv::Point2f(v[0], v[1]);
  return true;
}

// Smallest eigenvalue of the structure tensor (mean over a square window of
// half-size `radius`) at p: the gradient energy along the weakest direction,
// grey levels^2 per pixel. Flow there is only trustworthy when it is large.
double MinTextureEigenvalue(const cv::Mat& image, const cv::Point2f& p, int radius) {
  const int cx = cvRound(p.x), cy = cvRound(p.y);
  double xx = 0, yy = 0, xy = 0;
  int n = 0;
  for (int y = std::max(1, cy - radius); y <= std::min(image.rows - 2, cy + radius); ++y) {
    const uchar* row = image.ptr<uchar>(y);
    const uchar* up = image.ptr<uchar>(y - 1);
    const uchar* down = image.ptr<uchar>(y + 1);
    for (int x = std::max(1, cx - radius); x <= std::min(image.cols - 2, cx + radius); ++x) {
      const double gx = 0.5 * (row[x + 1] - row[x - 1]), gy = 0.5 * (down[x] - up[x]);
      xx += gx * gx;
      yy += gy * gy;
      xy += gx * gy;
      ++n;
    }
  }
  if (n == 0) return 0.0;
  xx /= n;
  yy /= n;
  xy /= n;
  return 0.5 * (xx + yy) - std::sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);
}

}  // namespace

void StabilizerConfig::Check() const {
  if (flow_width_px < 32) throw Error("StabilizerConfig: flow_width_px must be >= 32");
  if (!(flow_pyramid_scale > 0 && flow_pyramid_scale < 1))
    throw Error("StabilizerConfig: flow_pyramid_scale must be in (0, 1)");
  if (flow_levels < 1 || flow_iterations < 1) throw Error("StabilizerConfig: flow levels and iterations must be >= 1");
  if (flow_window_px < 3) throw Error("StabilizerConfig: flow_window_px must be >= 3");
  if (flow_poly_n != 5 && flow_poly_n != 7) throw Error("StabilizerConfig: flow_poly_n must be 5 or 7");
  if (!(flow_poly_sigma > 0)) throw Error("StabilizerConfig: flow_poly_sigma must be positive");
  if (grid_cols < 3 || grid_rows < 3) throw Error("StabilizerConfig: grid must be at least 3x3");
  if (!(min_texture >= 0)) throw Error("StabilizerConfig: min_texture must be >= 0");
  if (!(grid_margin >= 0 && grid_margin < 0.45)) throw Error("StabilizerConfig: grid_margin must be in [0, 0.45)");
  if (lookahead_frames < 0) throw Error("StabilizerConfig: lookahead_frames must be >= 0");
  if (!(path_window_s > 0)) throw Error("StabilizerConfig: path_window_s must be positive");
  if (!(cutoff_override_hz >= 0)) throw Error("StabilizerConfig: cutoff_override_hz must be >= 0");
  if (!(no_flapping_cutoff_hz > 0)) throw Error("StabilizerConfig: no_flapping_cutoff_hz must be positive");
  if (!(warmup_cutoff_hz > 0)) throw Error("StabilizerConfig: warmup_cutoff_hz must be positive");
  if (!(max_correction_deg > 0 && max_correction_deg < 90))
    throw Error("StabilizerConfig: max_correction_deg must be in (0, 90)");
  fit.Check();
  flapping.Check();
  harmonics.Check();
  warp.Check();
}

VideoStabilizer::VideoStabilizer(const StabilizerConfig& config, const CameraModel& camera, double fps)
    : config_(config),
      camera_(camera.Clone()),
      fps_(fps),
      warper_(camera, config.warp),
      estimator_(config.flapping, fps) {
  config_.Check();
  if (!(fps > 0)) throw Error("VideoStabilizer: fps must be positive");
  const int flow_width = std::min(config_.flow_width_px, camera.width);
  flow_scale_ = static_cast<double>(flow_width) / camera.width;
  flow_size_ = cv::Size(flow_width, std::max(kMinFlowHeightPx, static_cast<int>(std::lround(camera.height * flow_scale_))));
  cv::createHanningWindow(hann_, flow_size_, CV_32F);
  for (int j = 0; j < config_.grid_rows; ++j) {
    for (int i = 0; i < config_.grid_cols; ++i) {
      const double m = config_.grid_margin;
      const double sx = m + (1 - 2 * m) * i / (config_.grid_cols - 1);
      const double sy = m + (1 - 2 * m) * j / (config_.grid_rows - 1);
      const cv::Point2f p(static_cast<float>(sx * (flow_size_.width - 1)),
                          static_cast<float>(sy * (flow_size_.height - 1)));
      grid_.push_back(p);
      grid_rays_.push_back(camera_->Unproject(Vec2((p.x + 0.5) / flow_scale_ - 0.5,
                                                   (p.y + 0.5) / flow_scale_ - 0.5)));
    }
  }
}

const Mat3& VideoStabilizer::OrientationOf(int index) const {
  return orientations_.at(static_cast<size_t>(index - first_orientation_index_));
}

void VideoStabilizer::MeasureMotion(const cv::Mat& grey, Pending* frame) {
  Timer timer;
  cv::Mat small;
  cv::resize(grey, small, flow_size_, 0, 0, cv::INTER_AREA);
  if (config_.flow_normalize_exposure) {
    // Farneback assumes constant brightness; outdoor exposure drifts and jumps
    // between frames would read as motion. A global gain/offset to a fixed
    // mean and std removes them (local shadows remain).
    cv::Scalar mean, std;
    cv::meanStdDev(small, mean, std);
    if (std[0] > 0) {
      const double gain = kFlowTargetStd / std[0];
      small.convertTo(small, CV_8U, gain, kFlowTargetMean - gain * mean[0]);
    }
  }
  if (previous_small_.empty()) {
    previous_small_ = small;
    orientations_.push_back(Mat3::Identity());
    frame->times.Add("flow", timer.ElapsedMs());
    frame->times.Add("fit", 0.0);
    return;
  }
  // Flapping moves the whole image by tens of pixels between frames, more
  // than Farneback's pyramid recovers from a zero start on weakly textured
  // scenes; a phase-correlation global shift is a cheap, robust initial flow.
  cv::Mat flow;
  int flags = 0;
  if (config_.flow_global_init) {
    cv::Mat previous_f, current_f;
    previous_small_.convertTo(previous_f, CV_32F);
    small.convertTo(current_f, CV_32F);
    const cv::Point2d shift = cv::phaseCorrelate(previous_f, current_f, hann_);
    flow.create(small.size(), CV_32FC2);
    flow.setTo(cv::Scalar(shift.x, shift.y));
    flags |= cv::OPTFLOW_USE_INITIAL_FLOW;
  }
  cv::calcOpticalFlowFarneback(previous_small_, small, flow, config_.flow_pyramid_scale, config_.flow_levels,
                               config_.flow_window_px, config_.flow_iterations, config_.flow_poly_n,
                               config_.flow_poly_sigma, flags);
  // d(t), Eq. 3, averaged over the image, in full-resolution pixels.
  double sum_magnitude = 0.0;
  for (int v = 0; v < flow.rows; ++v) {
    // sqrt, not std::hypot: no overflow risk at these magnitudes, and
    // std::hypot's exact rounding is several times slower.
    const float* row = flow.ptr<float>(v);
    float row_sum = 0.0f;
    for (int u = 0; u < 2 * flow.cols; u += 2) row_sum += std::sqrt(row[u] * row[u] + row[u + 1] * row[u + 1]);
    sum_magnitude += row_sum;
  }
  const double displacement_px = sum_magnitude / (flow.total() * flow_scale_);
  frame->times.Add("flow", timer.ElapsedMs());

  timer.Restart();
  // Rotation fit from the grid samples.
  std::vector<Vec3> rays_prev, rays_curr;
  std::vector<cv::Point2f> moved(grid_.size());
  std::vector<bool> moved_valid(grid_.size(), false);
  for (size_t i = 0; i < grid_.size(); ++i) {
    cv::Point2f u;
    if (!SampleFlow(flow, grid_[i], &u)) continue;
    const cv::Point2f q = grid_[i] + u;
    moved[i] = q;
    // Textureless samples (sky, haze, blur) carry no motion, and Farneback
    // fills them with ~zero flow that would pull the fit toward no rotation.
    const double texture = MinTextureEigenvalue(previous_small_, grid_[i], config_.flow_window_px / 2);
    moved_valid[i] = q.x >= 0 && q.y >= 0 && q.x <= flow.cols - 1 && q.y <= flow.rows - 1 &&
                     texture >= config_.min_texture * config_.min_texture;
    if (!moved_valid[i]) continue;
    rays_prev.push_back(grid_rays_[i]);
    rays_curr.push_back(camera_->Unproject(Vec2((q.x + 0.5) / flow_scale_ - 0.5, (q.y + 0.5) / flow_scale_ - 0.5)));
  }
  const RotationFitResult fit =
      FitRotation(rays_prev, rays_curr, camera_->Intrinsics().fx, config_.fit);
  const Mat3 R_curr_prev = fit.valid ? fit.R_curr_prev : Mat3::Identity();
  orientations_.push_back(R_curr_prev * orientations_.back());
  estimator_.PushRotation(LogSO3(R_curr_prev));
  frame->diagnostics.displacement_px = displacement_px;
  frame->diagnostics.fit_rms_px = fit.rms_px;
  frame->diagnostics.fit_inlier_fraction = fit.inlier_fraction;
  frame->diagnostics.R_cur_prev = R_curr_prev;
  frame->diagnostics.rotation_valid = fit.valid;

  // a(t-1), Eq. 5: grid points of frame t-2 chained through flow t-2 -> t-1
  // (tracked_) and flow t-1 -> t.
  if (have_tracked_ && !pending_.empty()) {
    double sum_norm = 0.0;
    Vec2 sum_vector = Vec2::Zero();
    int count = 0;
    for (size_t i = 0; i < grid_.size(); ++i) {
      if (!tracked_valid_[i]) continue;
      cv::Point2f u;
      if (!SampleFlow(flow, tracked_[i], &u)) continue;
      const cv::Point2f next = tracked_[i] + u;
      const cv::Point2f second = next + grid_[i] - 2.0f * tracked_[i];
      const Vec2 a(second.x / flow_scale_, second.y / flow_scale_);
      sum_norm += a.norm();
      sum_vector += a;
      ++count;
    }
    if (count > 0) {
      StabilizerDiagnostics& previous = pending_.back().diagnostics;
      previous.acceleration_px = sum_norm / count;
      previous.mean_acceleration_px = sum_vector / count;
      estimator_.PushAcceleration(sum_vector / count);
    }
  }
  previous_small_ = small;
  tracked_ = moved;
  tracked_valid_ = moved_valid;
  have_tracked_ = true;
  frame->times.Add("fit", timer.ElapsedMs());
}

std::optional<StabilizedFrame> VideoStabilizer::Push(double timestamp, const cv::Mat& image) {
  const std::string where = "VideoStabilizer: frame " + std::to_string(next_index_);
  if (image.empty()) throw Error(where + " is empty");
  if (image.cols != camera_->width || image.rows != camera_->height)
    throw Error(where + " is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                ", the camera is " + std::to_string(camera_->width) + "x" + std::to_string(camera_->height));
  if (image.type() != CV_8UC1 && image.type() != CV_8UC3)
    throw Error(where + " must be 8-bit grey or BGR");
  Pending frame;
  frame.index = next_index_++;
  frame.timestamp = timestamp;
  frame.image = image;
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  MeasureMotion(grey, &frame);
  pending_.push_back(std::move(frame));
  if (static_cast<int>(pending_.size()) <= config_.lookahead_frames) return std::nullopt;
  Pending ready = std::move(pending_.front());
  pending_.pop_front();
  return Output(std::move(ready));
}

std::vector<StabilizedFrame> VideoStabilizer::Flush() {
  std::vector<StabilizedFrame> out;
  while (!pending_.empty()) {
    Pending ready = std::move(pending_.front());
    pending_.pop_front();
    out.push_back(Output(std::move(ready)));
  }
  return out;
}

StabilizedFrame VideoStabilizer::Output(Pending frame) {
  Timer timer;
  StabilizedFrame out;
  out.index = frame.index;
  out.timestamp = frame.timestamp;
  out.diagnostics = frame.diagnostics;
  out.times = frame.times;

  // The window: path_window_s of orientations ending at the newest frame,
  // expressed relative to frame t so the components stay small and additive.
  const int newest = first_orientation_index_ + static_cast<int>(orientations_.size()) - 1;
  const int window = std::max(kMinPathWindowFrames, static_cast<int>(std::lround(config_.path_window_s * fps_)));
  const int first = std::max(first_orientation_index_, newest - window + 1);
  const Mat3 R_t_w_inverse = OrientationOf(frame.index).transpose();
  std::vector<Vec3> path;
  for (int k = first; k <= newest; ++k) path.push_back(LogSO3(OrientationOf(k) * R_t_w_inverse));

  const FlappingEstimate estimate = estimator_.Estimate();
  double cutoff_hz = estimate.ready ? config_.no_flapping_cutoff_hz : config_.warmup_cutoff_hz;
  double mean_period_s = 0.0;
  if (estimate.flapping) {
    cutoff_hz = estimate.frequency_hz;
    mean_period_s = 1.0 / estimate.frequency_hz;
  }
  if (config_.cutoff_override_hz > 0) cutoff_hz = config_.cutoff_override_hz;
  if (estimate.flapping && config_.harmonics.harmonics > 0)
    path = RemoveFlappingHarmonics(path, fps_, estimate.frequency_hz, config_.harmonics);
  // The smoothed orientation relative to the measured one, R_smooth_t = Exp(theta).
  Vec3 theta = FilterPathAt(path, frame.index - first, fps_, cutoff_hz, mean_period_s);
  const double max_angle = config_.max_correction_deg * kDegToRad;
  if (theta.norm() > max_angle) theta *= max_angle / theta.norm();
  out.R_virtual_real = ExpSO3(theta);
  out.diagnostics.flapping = estimate;
  out.diagnostics.cutoff_hz = cutoff_hz;
  out.diagnostics.correction_rad = theta;
  out.times.Add("fft", timer.ElapsedMs());

  timer.Restart();
  warper_.Warp(frame.image, out.R_virtual_real.transpose(), &out.image, &out.mask);
  out.times.Add("remap", timer.ElapsedMs());

  // Orientations older than the window of the next output are no longer needed.
  const int keep_from = std::min(frame.index + 1, newest - window + 1);
  while (first_orientation_index_ < keep_from && orientations_.size() > 1) {
    orientations_.pop_front();
    ++first_orientation_index_;
  }
  return out;
}

}  // namespace fwslam
