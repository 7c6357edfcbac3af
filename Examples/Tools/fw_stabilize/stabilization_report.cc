#include "stabilization_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "fwslam/core/error.h"
#include "fwslam/io/atomic_file.h"

namespace fwslam {
namespace {


std::string Number(double value) {
  if (!std::isfinite(value)) return "null";
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

void InterFramePsnr::Add(const cv::Mat& grey) {
  const cv::Size s = grey.size();
  const cv::Rect crop(static_cast<int>(s.width * (1 - crop_fraction_) / 2),
                      static_cast<int>(s.height * (1 - crop_fraction_) / 2),
                      static_cast<int>(s.width * crop_fraction_), static_cast<int>(s.height * crop_fraction_));
  const cv::Mat current = grey(crop).clone();
  if (!previous_.empty()) {
    // PSNR is infinite for identical frames; cap it at 100 dB like identical 8-bit images.
    sum_ += std::min(100.0, cv::PSNR(previous_, current));
    ++count_;
  }
  previous_ = current;
}

void StabilizationReport::WriteJson(const std::string& path) const {
  // Built in memory, then written atomically like every output (io/atomic_file.h).
  std::ostringstream out;
  const double gain = psnr_before_db > 0 ? 100.0 * (psnr_after_db / psnr_before_db - 1.0) : 0.0;
  out << "{\n  \"settings\": " << Quoted(settings_path) << ",\n  \"sequence\": " << Quoted(sequence_path)
      << ",\n  \"frames\": " << frames.size() << ",\n  \"psnr\": {\"crop_fraction\": " << Number(crop_fraction)
      << ", \"before_db\": " << Number(psnr_before_db) << ", \"after_db\": " << Number(psnr_after_db)
      << ", \"gain_percent\": " << Number(gain) << "},\n  \"stage_median_ms\": {";
  bool first = true;
  for (const std::string& stage : statistics.Stages()) {
    out << (first ? "" : ", ") << Quoted(stage) << ": " << Number(statistics.Median(stage));
    first = false;
  }
  out << "},\n  \"flapping_hz\": [";
  for (size_t i = 0; i < frames.size(); ++i) {
    const FlappingEstimate& f = frames[i].diagnostics.flapping;
    out << (i ? ", " : "") << "[" << Number(frames[i].timestamp) << ", " << Number(f.frequency_hz) << "]";
  }
  out << "],\n  \"per_frame\": [\n";
  for (size_t i = 0; i < frames.size(); ++i) {
    const FrameRecord& r = frames[i];
    const StabilizerDiagnostics& d = r.diagnostics;
    out << "    {\"index\": " << r.index << ", \"t\": " << Number(r.timestamp)
        << ", \"flapping\": " << (d.flapping.flapping ? "true" : "false")
        << ", \"flapping_hz\": " << Number(d.flapping.frequency_hz)
        << ", \"spectral_hz\": " << Number(d.flapping.spectral_hz)
        << ", \"segmentation_hz\": " << Number(d.flapping.segmentation_hz)
        << ", \"cutoff_hz\": " << Number(d.cutoff_hz) << ", \"d_px\": " << Number(d.displacement_px)
        << ", \"a_px\": " << Number(d.acceleration_px) << ", \"correction_deg\": ["
        << Number(d.correction_rad.x() * kRadToDeg) << ", " << Number(d.correction_rad.y() * kRadToDeg) << ", "
        << Number(d.correction_rad.z() * kRadToDeg) << "], \"times_ms\": {";
    const auto& entries = r.times.Entries();
    for (size_t k = 0; k < entries.size(); ++k)
      out << (k ? ", " : "") << Quoted(entries[k].first) << ": " << Number(entries[k].second);
    out << "}}" << (i + 1 < frames.size() ? "," : "") << "\n";
  }
  out << "  ]\n}\n";
  WriteFileAtomically(path, out.str());
}

std::string StabilizationReport::Table() const {
  std::vector<double> hz;
  int detected = 0;
  for (const FrameRecord& r : frames) {
    if (r.diagnostics.flapping.flapping) {
      hz.push_back(r.diagnostics.flapping.frequency_hz);
      ++detected;
    }
  }
  char line[160];
  std::ostringstream out;
  std::snprintf(line, sizeof(line), "%-30s %10s %10s\n", "", "before", "after");
  out << line;
  const double gain = psnr_before_db > 0 ? 100.0 * (psnr_after_db / psnr_before_db - 1.0) : 0.0;
  std::snprintf(line, sizeof(line), "%-30s %7.2f dB %7.2f dB  (%+.1f %%)\n", "mean inter-frame PSNR",
                psnr_before_db, psnr_after_db, gain);
  out << line;
  if (detected > 0) {
    std::snprintf(line, sizeof(line), "%-30s median %.2f Hz on %d of %zu frames\n", "flapping frequency",
                  Median(hz), detected, frames.size());
  } else {
    std::snprintf(line, sizeof(line), "%-30s none detected\n", "flapping frequency");
  }
  out << line;
  std::ostringstream times;
  double total = 0.0;
  for (const std::string& stage : statistics.Stages()) {
    times << " " << stage << " " << Number(statistics.Median(stage));
    total += statistics.Median(stage);
  }
  std::snprintf(line, sizeof(line), "%-30s", "median ms per frame");
  out << line << times.str() << " (sum " << Number(total) << ")\n";
  return out.str();
}

}  // namespace fwslam
