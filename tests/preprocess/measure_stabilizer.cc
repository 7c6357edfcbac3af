// measure_stabilizer SEQUENCE_DIR [--lookahead N] [--window S] [--harmonics N] [--periods P]
//                    [--flow-width PX] [--huber PX] [--dump FILE]
//
// Developer tool (not a test): runs the stabilizer with its defaults over a
// fw_synth sequence and splits what it leaves of the true jitter into its
// causes, so a flight on which it does badly can be diagnosed:
//   residual        RMS angle of the virtual camera to the jitter-free path,
//                   as a fraction of the real camera's (the issue #18 metric);
//   from 1 s on     the same without the first second (the first frames
//                   have almost no look-ahead and no frequency estimate);
//   filter only     the path filter without the flapping harmonics (same
//                   window, f_c, period mean per frame) run on the TRUE
//                   orientations: what the filter alone leaves (look-ahead,
//                   period mean, drift); "true f": with the true frequency;
//   harmonics       the same with the flapping harmonics removed first, the
//                   stabilizer's default (per second of flight, too);
//   fit error       RMS of the measured inter-frame rotation against the
//                   truth, per camera axis (translation parallax, lens).
// The difference between the residual and the true-path figures is what the
// flow-to-rotation fit adds. --dump writes per frame: index, true and
// estimated frequency, true jitter, filter-only and actual residual (rad).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "fwslam/core/error.h"
#include "fwslam/preprocess/flapping_harmonics.h"
#include "fwslam/preprocess/path_filter.h"
#include "fwslam/preprocess/video_stabilizer.h"
#include "rendered_sequence.h"
#include "stabilizer_residual.h"
#include "synthetic_rotation.h"

namespace fwslam {
namespace {

constexpr char kUsage[] =
    "usage: measure_stabilizer SEQUENCE_DIR [--lookahead N] [--window S] [--harmonics N] [--periods P] [--flow-width PX] [--huber PX] [--dump FILE]";

int Run(int argc, char** argv) {
  if (argc < 2) throw Error(kUsage);
  StabilizerConfig config;
  FlappingHarmonicsConfig& harmonics = config.harmonics;
  std::string dump_path;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--lookahead") {
      config.lookahead_frames = std::stoi(argv[i + 1]);
    } else if (flag == "--window") {
      config.path_window_s = std::stod(argv[i + 1]);
    } else if (flag == "--harmonics") {
      harmonics.harmonics = std::stoi(argv[i + 1]);
    } else if (flag == "--periods") {
      harmonics.periods = std::stod(argv[i + 1]);
    } else if (flag == "--flow-width") {
      config.flow_width_px = std::stoi(argv[i + 1]);
    } else if (flag == "--huber") {
      config.fit.huber_px = std::stod(argv[i + 1]);
    } else if (flag == "--dump") {
      dump_path = argv[i + 1];
    } else {
      throw Error("measure_stabilizer: unknown option " + flag + "; " + kUsage);
    }
  }
  const testing::RenderedSequence seq = testing::LoadRenderedSequence(argv[1]);
  const testing::StabilizedRun run = testing::RunStabilizer(seq, config);
  const testing::JitterResidual residual = testing::MeasureResidual(seq, run.frames);

  // The filter alone, on the true orientations (R_c_w relative to frame 0).
  const int window = std::max(4, static_cast<int>(std::lround(config.path_window_s * seq.fps)));
  const int n = static_cast<int>(run.frames.size());
  std::vector<Mat3> R_c_w(n);
  for (int i = 0; i < n; ++i) R_c_w[i] = seq.T_w_c[i].linear().transpose() * seq.T_w_c[0].linear();
  double sum_filter = 0.0, sum_filter_true_f = 0.0, sum_harmonic = 0.0;
  std::vector<double> per_second_harmonic(static_cast<size_t>(n / seq.fps) + 1, 0.0), per_second_jitter(per_second_harmonic.size(), 0.0);
  FILE* dump = dump_path.empty() ? nullptr : std::fopen(dump_path.c_str(), "w");
  if (!dump_path.empty() && !dump) throw Error(dump_path + ": cannot be written");
  for (int t = 0; t < n; ++t) {
    const StabilizerDiagnostics& d = run.frames[t].diagnostics;
    const int newest = std::min(n - 1, t + config.lookahead_frames);
    const int first = std::max(0, newest - window + 1);
    std::vector<Vec3> path;
    for (int k = first; k <= newest; ++k) path.push_back(LogSO3(R_c_w[k] * R_c_w[t].transpose()));
    const Mat3 R_w_smooth = seq.T_w_c_smooth[t].linear(), R_w_real = seq.T_w_c[t].linear();
    auto residual_of = [&](double cutoff_hz, double period_s) {
      const Vec3 theta = FilterPathAt(path, t - first, seq.fps, cutoff_hz, period_s);
      return std::pow(testing::AngleDeg(R_w_smooth, R_w_real * ExpSO3(theta).transpose()), 2);
    };
    if (dump) {
      const Vec3 theta = FilterPathAt(path, t - first, seq.fps, d.cutoff_hz, d.flapping.flapping ? 1.0 / d.flapping.frequency_hz : 0.0);
      const Vec3 jitter = LogSO3(R_w_smooth.transpose() * R_w_real);
      const Vec3 e_filter = LogSO3(R_w_smooth.transpose() * R_w_real * ExpSO3(theta).transpose());
      const Vec3 e_actual = LogSO3(R_w_smooth.transpose() * R_w_real * run.frames[t].R_virtual_real.transpose());
      std::fprintf(dump, "%d %.4f %.4f", t, seq.flap_hz[t], d.flapping.frequency_hz);
      for (const Vec3& v : {jitter, e_filter, e_actual}) std::fprintf(dump, " %.6f %.6f %.6f", v.x(), v.y(), v.z());
      std::fprintf(dump, "\n");
    }
    if (d.flapping.flapping && harmonics.harmonics > 0) {
      const double f = d.flapping.frequency_hz;
      const std::vector<Vec3> cleaned = RemoveFlappingHarmonics(path, seq.fps, f, harmonics);
      const Vec3 theta = FilterPathAt(cleaned, t - first, seq.fps, d.cutoff_hz, 1.0 / f);
      const double e2 = std::pow(testing::AngleDeg(R_w_smooth, R_w_real * ExpSO3(theta).transpose()), 2);
      sum_harmonic += e2;
      per_second_harmonic[static_cast<size_t>(t / seq.fps)] += e2;
      per_second_jitter[static_cast<size_t>(t / seq.fps)] += std::pow(testing::AngleDeg(R_w_smooth, R_w_real), 2);
    } else {
      sum_harmonic += residual_of(d.cutoff_hz, 0.0);
    }
    sum_filter += residual_of(d.cutoff_hz, d.flapping.flapping ? 1.0 / d.flapping.frequency_hz : 0.0);
    const double f = seq.flap_hz[t];
    sum_filter_true_f += f > 0 ? residual_of(f, 1.0 / f) : residual_of(d.cutoff_hz, 0.0);
  }
  // Fit error per camera axis.
  Vec3 sum_fit = Vec3::Zero(), sum_rotation = Vec3::Zero();
  for (int i = 1; i < n; ++i) {
    const Mat3 R_true = seq.T_w_c[i].linear().transpose() * seq.T_w_c[i - 1].linear();
    const Vec3 error = LogSO3(run.frames[i].diagnostics.R_cur_prev * R_true.transpose());
    sum_fit += error.cwiseAbs2();
    sum_rotation += LogSO3(R_true).cwiseAbs2();
  }
  const Vec3 fit_rms = (sum_fit / (n - 1)).cwiseSqrt() * kRadToDeg;
  const Vec3 rotation_rms = (sum_rotation / (n - 1)).cwiseSqrt() * kRadToDeg;
  double frequency_error = 0.0;
  int counted = 0;
  for (int i = 0; i < n; ++i) {
    if (!run.frames[i].diagnostics.flapping.flapping) continue;
    frequency_error += std::abs(run.frames[i].diagnostics.flapping.frequency_hz - seq.flap_hz[i]);
    ++counted;
  }
  std::printf("%s: %d frames, jitter %.3f deg -> %.3f deg (residual %.1f %%)\n", argv[1], n, residual.before_deg,
              residual.after_deg, 100.0 * residual.Fraction());
  const testing::JitterResidual settled = testing::MeasureResidual(seq, run.frames, 1.0);
  std::printf("  from 1 s on: %.3f deg -> %.3f deg (residual %.1f %%)\n", settled.before_deg, settled.after_deg,
              100.0 * settled.Fraction());
  std::printf("  filter only on the true path: %.1f %%, with the true frequency: %.1f %%\n",
              100.0 * std::sqrt(sum_filter / n) / residual.before_deg,
              100.0 * std::sqrt(sum_filter_true_f / n) / residual.before_deg);
  std::printf("  harmonics removed, then the filter, on the true path: %.1f %%\n",
              100.0 * std::sqrt(sum_harmonic / n) / residual.before_deg);
  std::printf("  per second:");
  for (size_t i = 0; i < per_second_harmonic.size(); ++i) std::printf(" %.1f", per_second_jitter[i] > 0 ? 100.0 * std::sqrt(per_second_harmonic[i] / per_second_jitter[i]) : 0.0);
  std::printf("\n");
  std::printf("  inter-frame rotation rms (x,y,z) %.3f %.3f %.3f deg, fit error %.3f %.3f %.3f deg\n",
              rotation_rms.x(), rotation_rms.y(), rotation_rms.z(), fit_rms.x(), fit_rms.y(), fit_rms.z());
  std::printf("  flapping detected in %d frames, mean |f - f_true| %.2f Hz\n", counted,
              counted > 0 ? frequency_error / counted : 0.0);
  return 0;
}

}  // namespace
}  // namespace fwslam

int main(int argc, char** argv) {
  try {
    return fwslam::Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
