// fw_synth: renders a synthetic flapping-wing sequence folder.
//   fw_synth --preset straight|slight|sharp|circle|figure8 --out DIR [--width W --height H
//            --seconds S --fps F --speed M_PER_S --max-bank DEG --seed N --no-jitter --no-blur
//            --illumination none|outdoor|dark-alternating --dark-light F --dark-stretch S
//            --auto-exposure TAU_S --auto-exposure-max-gain G --flap-hz A:B --texture IMAGE...
//            --altitude M --camera-pitch DEG --building-density N --building-height A:B
//            --building-clusters R --focal-ratio F --distortion K1:K2[:P1:P2:K3]
//            --flap-pitch DEG --objects SCALE --visibility M --flap-drift-period S
//            --clearance M --heave M --vibration DEG --laps N --blackout START:DURATION]
// --altitude, --camera-pitch and the building flags shape the view: a low
// flight pitched up a little brings the horizon into the frame at each wing
// beat; --building-clusters R groups the buildings into blocks of radius R m.
// --focal-ratio and --distortion change the lens, --objects scales every
// object density, --visibility the haze: looks other than fw_synth's own.
// --dark-light and --dark-stretch set how dark and how long the dark stretches
// of dark-alternating are; --auto-exposure adds a camera gain that follows the
// light with a lag and amplifies the sensor noise with it.
// --speed and --max-bank set a flight's length and how tight its turns may be
// (e.g. a full 461 m circle in 17.8 s); without them the preset's Table II
// speed and a 30 deg bank limit apply.
// --focal-ratio, --distortion, --camera-pitch and --altitude give another lens
// (fx = F * width; radial k1, k2 with no tangential term) and another view
// of the scene than the defaults, so a test can check that the system does
// not depend on fw_synth's one look; --flap-pitch sets the flapping pitch
// amplitude and --objects scales the density of buildings, trees and poles
// (0: bare ground, a near-planar scene); --visibility sets the haze's
// e-folding distance (a long one keeps the far ground and the horizon textured).
// --flap-drift-period sets the slowest period of the flapping frequency's
// drift, --clearance how far below the path objects stay, --heave and
// --vibration the flapping heave and the motor vibration amplitudes (so
// their share in what the stabilizer leaves can be measured).
// --laps N flies the circle preset N times round (1.25: back over the start,
// then on over the first quarter again); --blackout START:DURATION makes the
// frames of that stretch (s) black, the sensor's read noise only (a covered
// lens, a dropped video link), while the camera flies on.

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fwslam/core/error.h"
#include "fwslam/synth/render_sequence.h"

namespace {

constexpr const char* kUsage =
    "usage: fw_synth --preset straight|slight|sharp|circle|figure8 --out DIR [--width W --height H --seconds S "
    "--fps F --speed M_PER_S --max-bank DEG --seed N --no-jitter --no-blur --illumination none|outdoor|dark-alternating --dark-light F --dark-stretch S --auto-exposure TAU_S "
    "--auto-exposure-max-gain G --flap-hz A:B "
    "--texture IMAGE... --altitude M --camera-pitch DEG --building-density N --building-height A:B "
    "--building-clusters R --focal-ratio F --distortion K1:K2[:P1:P2:K3] --flap-pitch DEG --objects SCALE "
    "--visibility M --flap-drift-period S --clearance M --heave M --vibration DEG --laps N "
    "--blackout START:DURATION]";

double ParseNumber(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw fwslam::Error("fw_synth: " + flag + " expects a number, got '" + text + "'");
  }
  return value;
}

/// "A:B" into two numbers.
void ParseRange(const std::string& flag, const std::string& text, double* a, double* b) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) throw fwslam::Error("fw_synth: " + flag + " expects A:B, got '" + text + "'");
  *a = ParseNumber(flag, text.substr(0, colon));
  *b = ParseNumber(flag, text.substr(colon + 1));
}

int ParseInt(const std::string& flag, const std::string& text) {
  const double value = ParseNumber(flag, text);
  if (value != static_cast<double>(static_cast<long long>(value)) || std::abs(value) > 1e9) {
    throw fwslam::Error("fw_synth: " + flag + " expects an integer, got '" + text + "'");
  }
  return static_cast<int>(value);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    fwslam::SynthOptions options;
    std::string out;
    bool have_preset = false;
    const std::vector<std::string> args(argv + 1, argv + argc);
    for (size_t i = 0; i < args.size(); ++i) {
      const std::string& flag = args[i];
      auto value = [&]() -> const std::string& {
        if (i + 1 >= args.size() || args[i + 1].rfind("--", 0) == 0) {
          throw fwslam::Error("fw_synth: " + flag + " needs a value");
        }
        return args[++i];
      };
      if (flag == "--preset") {
        options.preset = value();
        have_preset = true;
      } else if (flag == "--out") {
        out = value();
      } else if (flag == "--width") {
        options.width = ParseInt(flag, value());
      } else if (flag == "--height") {
        options.height = ParseInt(flag, value());
      } else if (flag == "--seconds") {
        options.seconds = ParseNumber(flag, value());
        if (options.seconds <= 0) throw fwslam::Error("fw_synth options: seconds must be positive");
      } else if (flag == "--fps") {
        options.fps = ParseNumber(flag, value());
      } else if (flag == "--speed") {
        options.speed_mps = ParseNumber(flag, value());
        if (options.speed_mps <= 0) throw fwslam::Error("fw_synth options: speed must be positive");
      } else if (flag == "--max-bank") {
        options.max_bank_deg = ParseNumber(flag, value());
      } else if (flag == "--seed") {
        const std::string& text = value();
        char* end = nullptr;
        options.seed = std::strtoull(text.c_str(), &end, 10);
        if (text.empty() || text[0] == '-' || end != text.c_str() + text.size()) {
          throw fwslam::Error("fw_synth: --seed expects a non-negative integer, got '" + text + "'");
        }
      } else if (flag == "--no-jitter") {
        options.jitter = false;
      } else if (flag == "--no-blur") {
        options.blur = false;
      } else if (flag == "--illumination") {
        options.illumination = value();
      } else if (flag == "--dark-light") {
        options.dark_light = ParseNumber(flag, value());
      } else if (flag == "--dark-stretch") {
        options.dark_stretch_s = ParseNumber(flag, value());
      } else if (flag == "--auto-exposure") {
        options.auto_exposure_tau_s = ParseNumber(flag, value());
      } else if (flag == "--auto-exposure-max-gain") {
        options.auto_exposure_max_gain = ParseNumber(flag, value());
      } else if (flag == "--flap-hz") {
        ParseRange(flag, value(), &options.flap_hz_min, &options.flap_hz_max);
      } else if (flag == "--altitude") {
        options.altitude_m = ParseNumber(flag, value());
      } else if (flag == "--camera-pitch") {
        options.camera_pitch_deg = ParseNumber(flag, value());
      } else if (flag == "--building-density") {
        options.building_density = ParseNumber(flag, value());
      } else if (flag == "--building-height") {
        ParseRange(flag, value(), &options.building_height_min_m, &options.building_height_max_m);
      } else if (flag == "--building-clusters") {
        options.building_cluster_radius_m = ParseNumber(flag, value());
      } else if (flag == "--focal-ratio") {
        options.focal_ratio = ParseNumber(flag, value());
      } else if (flag == "--distortion") {
        // K1:K2 (the tangential and k3 terms zero) or all five, OpenCV's order.
        const std::string& text = value();
        std::vector<double> k;
        for (size_t start = 0;;) {
          const size_t colon = text.find(':', start);
          const size_t length = colon == std::string::npos ? std::string::npos : colon - start;
          k.push_back(ParseNumber(flag, text.substr(start, length)));
          if (colon == std::string::npos) break;
          start = colon + 1;
        }
        if (k.size() != 2 && k.size() != 5) {
          throw fwslam::Error("fw_synth: --distortion expects K1:K2 or K1:K2:P1:P2:K3, got '" + text + "'");
        }
        k.resize(5, 0.0);
        options.k1 = k[0];
        options.k2 = k[1];
        options.p1 = k[2];
        options.p2 = k[3];
        options.k3 = k[4];
      } else if (flag == "--flap-pitch") {
        options.flap_pitch_deg = ParseNumber(flag, value());
      } else if (flag == "--objects") {
        const double scale = ParseNumber(flag, value());
        options.building_density *= scale;
        options.tree_density *= scale;
        options.pole_density *= scale;
      } else if (flag == "--visibility") {
        options.visibility_m = ParseNumber(flag, value());
      } else if (flag == "--flap-drift-period") {
        options.flap_drift_period_s = ParseNumber(flag, value());
      } else if (flag == "--clearance") {
        options.object_clearance_m = ParseNumber(flag, value());
      } else if (flag == "--heave") {
        options.flap_heave_m = ParseNumber(flag, value());
      } else if (flag == "--vibration") {
        options.vibration_deg = ParseNumber(flag, value());
      } else if (flag == "--laps") {
        options.circle_laps = ParseNumber(flag, value());
      } else if (flag == "--blackout") {
        ParseRange(flag, value(), &options.blackout_start_s, &options.blackout_duration_s);
      } else if (flag == "--texture") {
        options.textures.push_back(value());
        while (i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0) options.textures.push_back(args[++i]);
      } else if (flag == "--help" || flag == "-h") {
        std::printf("%s\n", kUsage);
        return 0;
      } else {
        throw fwslam::Error("fw_synth: unknown argument '" + flag + "'; " + kUsage);
      }
    }
    if (!have_preset) throw fwslam::Error(std::string("fw_synth: --preset is required; ") + kUsage);
    if (out.empty()) throw fwslam::Error(std::string("fw_synth: --out is required; ") + kUsage);
    const fwslam::SequenceSummary summary = fwslam::RenderSequence(options, out);
    std::printf("fw_synth: %d frames %dx%d, path %.1f m, mean flapping %.2f Hz -> %s\n", summary.num_frames,
                options.width, options.height, summary.path_length_m, summary.mean_flap_hz, out.c_str());
    std::printf("fw_synth: took %.1f s (scene %.1f s, %.1f ms/frame rendering with %.2f sub-exposures, %.1f ms/frame "
                "PNG)\n", summary.render_seconds, summary.scene_seconds, summary.frame_ms, summary.mean_subexposures,
                summary.write_ms);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
