#include "fwslam/synth/render_sequence.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

#include <GeographicLib/LocalCartesian.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fwslam/core/error.h"
#include "fwslam/core/timer.h"
#include "fwslam/features/orb_extractor_config.h"
#include "fwslam/io/trajectory_io.h"
#include "synth_random.h"

namespace fwslam {
namespace {

constexpr uint64_t kGpsStream = 401;
// Fast zlib level with run-length matching: on the noisy frames this is both
// faster (~25 %) and smaller (~12 %) than the default strategy.
constexpr int kPngCompression = 1;
constexpr const char* kJitterComposition =
    "R_w_c_true = R_w_c_smooth * Exp(flap_r) * Exp(vib_r); p_w_true = p_w_smooth + R_w_c_smooth * t";

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File OpenForWriting(const std::string& path) {
  File file(std::fopen(path.c_str(), "w"));
  if (!file) ThrowInputError(path, "cannot open for writing");
  return file;
}

void CloseChecked(File file, const std::string& path) {
  const bool failed = std::ferror(file.get()) != 0;
  if (std::fclose(file.release()) != 0 || failed) ThrowInputError(path, "error while writing");
}

}  // namespace

void WriteCameraYaml(const SynthOptions& options, const PinholeRadTanCamera& camera, const std::string& path) {
  File f = OpenForWriting(path);
  const PinholeIntrinsics& k = camera.Intrinsics();
  const auto& d = camera.Coefficients();
  const ORBextractorConfig orb;
  std::fprintf(f.get(),
               "%%YAML:1.0\n"
               "# Camera of a fw_synth sequence (ORB-SLAM3 monocular settings, old key style).\n"
               "# Pinhole with OpenCV radial-tangential distortion; images are distorted.\n"
               "Camera.type: \"PinHole\"\n"
               "Camera.fx: %.17g\nCamera.fy: %.17g\nCamera.cx: %.17g\nCamera.cy: %.17g\n"
               "Camera.k1: %.17g\nCamera.k2: %.17g\nCamera.p1: %.17g\nCamera.p2: %.17g\nCamera.k3: %.17g\n"
               "Camera.width: %d\nCamera.height: %d\n"
               "Camera.fps: %.17g\n"
               "# Colour order of the images as cv::imread returns them (0: BGR, 1: RGB).\n"
               "Camera.RGB: 0\n"
               "ORBextractor.nFeatures: %d\nORBextractor.scaleFactor: %.17g\nORBextractor.nLevels: %d\n"
               "ORBextractor.iniThFAST: %d\nORBextractor.minThFAST: %d\n",
               k.fx, k.fy, k.cx, k.cy, d.k1, d.k2, d.p1, d.p2, d.k3, camera.width, camera.height, options.fps,
               orb.num_features, orb.scale_factor, orb.num_levels, orb.initial_fast_threshold,
               orb.min_fast_threshold);
  CloseChecked(std::move(f), path);
}

void WriteJitterCsv(const SynthRenderer& renderer, const std::string& path) {
  File f = OpenForWriting(path);
  std::fprintf(f.get(), "# %s; rotations axis-angle (rad) and t (m) in the smooth camera frame (x right, y down, z forward)\n",
               kJitterComposition);
  std::fprintf(f.get(), "timestamp,flap_rx,flap_ry,flap_rz,vib_rx,vib_ry,vib_rz,tx,ty,tz\n");
  for (int i = 0; i < renderer.NumFrames(); ++i) {
    const double t = renderer.FrameTime(i);
    const JitterSample j = renderer.Trajectory().Jitter(t);
    std::fprintf(f.get(), "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, j.flap_rotation.x(),
                 j.flap_rotation.y(), j.flap_rotation.z(), j.vibration_rotation.x(), j.vibration_rotation.y(),
                 j.vibration_rotation.z(), j.translation.x(), j.translation.y(), j.translation.z());
  }
  CloseChecked(std::move(f), path);
}

void WriteGpsCsv(const SynthRenderer& renderer, const std::string& path) {
  const SynthOptions& o = renderer.Options();
  const GeographicLib::LocalCartesian origin(o.gps_origin_lat_deg, o.gps_origin_lon_deg, o.gps_origin_alt_m);
  SynthRandom random(o.seed, kGpsStream);
  const double dt = 1.0 / o.gps_rate_hz;
  const double phi = std::exp(-dt / o.gps_walk_tau_s);  // First-order Gauss-Markov correlation per step.
  const Vec3 sigma(o.gps_walk_sigma_m, o.gps_walk_sigma_m, o.gps_walk_vertical_sigma_m);
  const Vec3 white(o.gps_white_sigma_m, o.gps_white_sigma_m, 1.5 * o.gps_white_sigma_m);
  Vec3 walk(sigma.x() * random.Normal(), sigma.y() * random.Normal(), sigma.z() * random.Normal());
  File f = OpenForWriting(path);
  std::fprintf(f.get(), "timestamp,latitude,longitude,altitude\n");
  const double last = renderer.FrameTime(renderer.NumFrames() - 1);
  for (int k = 0; k * dt <= last + 1e-9; ++k) {
    const double t = k * dt;
    if (k > 0) {
      for (int a = 0; a < 3; ++a) walk[a] = phi * walk[a] + sigma[a] * std::sqrt(1 - phi * phi) * random.Normal();
    }
    Vec3 p = renderer.Trajectory().TruePose(t).translation() + walk;
    for (int a = 0; a < 3; ++a) p[a] += white[a] * random.Normal();
    double lat = 0, lon = 0, alt = 0;
    origin.Reverse(p.x(), p.y(), p.z(), lat, lon, alt);
    std::fprintf(f.get(), "%.9f,%.10f,%.10f,%.4f\n", t, lat, lon, alt);
  }
  CloseChecked(std::move(f), path);
}

SequenceSummary RenderSequence(const SynthOptions& options, const std::string& out_dir) {
  const Timer timer;
  options.Check();
  const SynthRenderer renderer(options);
  const double scene_seconds = timer.ElapsedMs() * 1e-3;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(out_dir) / "images", ec);
  if (ec) ThrowInputError(out_dir, "cannot create the sequence folder (" + ec.message() + ")");
  const std::string dir = out_dir + "/";
  const int n = renderer.NumFrames();
  const SynthTrajectory& trajectory = renderer.Trajectory();

  SequenceSummary summary;
  summary.num_frames = n;
  summary.scene_seconds = scene_seconds;
  summary.path_length_m = trajectory.PathLength();
  std::vector<double> flap_hz(n, 0.0), gains(n, 1.0), camera_gains(n, 1.0);
  std::vector<int> subexposures(n, 1);
  std::vector<StampedPose> truth(n), smooth(n);
  File times = OpenForWriting(dir + "times.txt");
  File rgb = OpenForWriting(dir + "rgb.txt");
  std::fprintf(rgb.get(), "# color images\n# fw_synth sequence, preset %s\n# timestamp filename\n", options.preset.c_str());
  const std::vector<int> png = {cv::IMWRITE_PNG_COMPRESSION, kPngCompression, cv::IMWRITE_PNG_STRATEGY,
                                cv::IMWRITE_PNG_STRATEGY_RLE};
  for (int i = 0; i < n; ++i) {
    const double t = renderer.FrameTime(i);
    Timer frame_timer;
    const cv::Mat image = renderer.RenderFrame(i, &subexposures[i]);
    summary.frame_ms += frame_timer.ElapsedMs() / n;
    frame_timer.Restart();
    char name[32];
    std::snprintf(name, sizeof(name), "images/%06d.png", i);
    if (!cv::imwrite(dir + name, image, png)) ThrowInputError(dir + name, "cannot write image");
    summary.write_ms += frame_timer.ElapsedMs() / n;
    std::fprintf(times.get(), "%.9f\n", t);
    std::fprintf(rgb.get(), "%.9f %s\n", t, name);
    truth[i] = {t, trajectory.TruePose(t)};
    smooth[i] = {t, trajectory.SmoothPose(t)};
    flap_hz[i] = options.jitter ? trajectory.FlapFrequency(t) : 0.0;
    gains[i] = renderer.ExposureGain(t);
    camera_gains[i] = renderer.AutoExposureGain(t);
    summary.mean_flap_hz += flap_hz[i] / n;
    summary.mean_subexposures += static_cast<double>(subexposures[i]) / n;
  }
  CloseChecked(std::move(times), dir + "times.txt");
  CloseChecked(std::move(rgb), dir + "rgb.txt");
  WriteTumTrajectory(dir + "groundtruth.txt", truth, "true camera pose T_w_c (jitter included): t tx ty tz qx qy qz qw");
  WriteTumTrajectory(dir + "groundtruth_smooth.txt", smooth, "jitter-free base path T_w_c: t tx ty tz qx qy qz qw");
  WriteJitterCsv(renderer, dir + "jitter.csv");
  WriteGpsCsv(renderer, dir + "gps.csv");
  WriteCameraYaml(options, renderer.Camera(), dir + "camera.yaml");

  cv::FileStorage meta(dir + "meta.json", cv::FileStorage::WRITE | cv::FileStorage::FORMAT_JSON);
  if (!meta.isOpened()) ThrowInputError(dir + "meta.json", "cannot open for writing");
  const PinholeIntrinsics& k = renderer.Camera().Intrinsics();
  meta << "generator" << "fw_synth" << "preset" << options.preset;
  if (options.seed <= static_cast<uint64_t>(std::numeric_limits<int>::max())) {
    meta << "seed" << static_cast<int>(options.seed);
  } else {
    meta << "seed" << std::to_string(options.seed);
  }
  meta << "width" << options.width << "height" << options.height << "fps" << options.fps << "num_frames" << n
       << "duration_s" << trajectory.Duration() << "path_length_m" << trajectory.PathLength() << "speed_mps"
       << trajectory.Speed() << "altitude_m" << options.altitude_m << "altitude_wave_m" << options.altitude_wave_m
       << "camera_pitch_deg" << options.camera_pitch_deg << "altitude_wave_period_s" << options.altitude_wave_period_s
       << "focal_ratio" << options.focal_ratio << "max_bank_deg" << options.max_bank_deg << "circle_laps"
       << options.circle_laps << "blackout_start_s" << options.blackout_start_s << "blackout_duration_s"
       << options.blackout_duration_s;
  meta << "camera" << "{" << "fx" << k.fx << "fy" << k.fy << "cx" << k.cx << "cy" << k.cy << "k1" << options.k1
       << "k2" << options.k2 << "p1" << options.p1 << "p2" << options.p2 << "k3" << options.k3 << "}";
  meta << "jitter_enabled" << static_cast<int>(options.jitter) << "jitter_composition" << kJitterComposition
       << "flap_hz_min" << options.flap_hz_min << "flap_hz_max" << options.flap_hz_max << "flap_drift_period_s"
       << options.flap_drift_period_s << "flap_frequency_mean_hz"
       << summary.mean_flap_hz << "flap_frequency_hz" << flap_hz << "flap_pitch_deg" << options.flap_pitch_deg
       << "flap_yaw_deg" << options.flap_yaw_deg << "flap_roll_deg" << options.flap_roll_deg << "flap_heave_m"
       << options.flap_heave_m << "flap_harmonic_ratio" << options.flap_harmonic_ratio << "vibration_hz"
       << (options.jitter ? trajectory.VibrationFrequencies() : std::vector<double>()) << "vibration_deg"
       << options.vibration_deg << "vibration_m" << options.vibration_m << "vibration_hz_min" << options.vibration_hz_min
       << "vibration_hz_max" << options.vibration_hz_max;
  meta << "blur_enabled" << static_cast<int>(options.blur) << "exposure_ms" << options.exposure_ms << "blur_step_px"
       << options.blur_step_px << "max_subexposures" << options.max_subexposures
       << "subexposures" << subexposures << "illumination" << options.illumination << "exposure_gain" << gains
       << "noise_read_dn" << options.noise_read_dn << "noise_shot_gain" << options.noise_shot_gain << "vignetting"
       << options.vignetting << "visibility_m" << options.visibility_m;
  if (options.illumination == "dark-alternating")
    meta << "dark_light" << options.dark_light << "dark_stretch_s" << options.dark_stretch_s;
  if (options.auto_exposure_tau_s > 0)
    meta << "auto_exposure_tau_s" << options.auto_exposure_tau_s << "auto_exposure_max_gain"
         << options.auto_exposure_max_gain << "auto_exposure_gain" << camera_gains;
  meta << "textures" << "[";
  for (const std::string& texture : options.textures) meta << texture;
  meta << "]";
  meta << "ground_texel_m" << options.ground_texel_m << "ground_margin_m" << options.ground_margin_m
       << "building_density" << options.building_density << "building_height_min_m" << options.building_height_min_m
       << "building_height_max_m" << options.building_height_max_m << "building_cluster_radius_m"
       << options.building_cluster_radius_m << "tree_density" << options.tree_density << "pole_density"
       << options.pole_density << "object_clearance_m" << options.object_clearance_m << "num_objects"
       << static_cast<int>(renderer.Scene().Objects().size());
  meta << "gps" << "{" << "rate_hz" << options.gps_rate_hz << "origin_latitude" << options.gps_origin_lat_deg
       << "origin_longitude" << options.gps_origin_lon_deg << "origin_altitude" << options.gps_origin_alt_m
       << "walk_sigma_m" << options.gps_walk_sigma_m << "walk_vertical_sigma_m" << options.gps_walk_vertical_sigma_m
       << "walk_tau_s" << options.gps_walk_tau_s << "white_sigma_m" << options.gps_white_sigma_m << "}";
  meta.release();
  summary.render_seconds = timer.ElapsedMs() * 1e-3;
  return summary;
}

}  // namespace fwslam
