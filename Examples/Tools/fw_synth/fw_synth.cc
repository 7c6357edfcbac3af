// fw_synth: renders a synthetic flapping-wing sequence folder.
//   fw_synth --preset straight|slight|sharp|circle --out DIR [--width W --height H
//            --seconds S --fps F --speed M_PER_S --max-bank DEG --seed N --no-jitter --no-blur
//            --illumination none|outdoor|dark-alternating --dark-light F --dark-stretch S
//            --auto-exposure TAU_S --auto-exposure-max-gain G --flap-hz A:B --flap-drift-period S
//            --focal-ratio F --distortion K1:K2:P1:P2:K3 --pitch DEG --altitude M --clearance M
//            --buildings PER_1000M2 --heave M --vibration DEG --texture IMAGE...]
// --dark-light and --dark-stretch set how dark and how long the dark stretches
// of dark-alternating are; --auto-exposure adds a camera gain that follows the
// light with a lag and amplifies the sensor noise with it.
// --speed and --max-bank set a flight's length and how tight its turns may be
// (e.g. a full 461 m circle in 17.8 s); without them the preset's Table II
// speed and a 30 deg bank limit apply.
// --focal-ratio, --distortion, --pitch, --altitude, --clearance (objects stay
// this far below the path) and --buildings give flights a look other than the
// defaults' (another lens, low flight between tall buildings), so the
// front-end can be measured on footage it was not tuned on; --heave and
// --vibration set the flapping heave and the motor vibration amplitudes, so
// their share in what the stabilizer leaves can be measured.

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fwslam/core/error.h"
#include "fwslam/synth/render_sequence.h"

namespace {

constexpr const char* kUsage =
    "usage: fw_synth --preset straight|slight|sharp|circle --out DIR [--width W --height H --seconds S "
    "--fps F --speed M_PER_S --max-bank DEG --seed N --no-jitter --no-blur --illumination none|outdoor|dark-alternating --dark-light F --dark-stretch S --auto-exposure TAU_S "
    "--auto-exposure-max-gain G --flap-hz A:B --flap-drift-period S --focal-ratio F --distortion K1:K2:P1:P2:K3 "
    "--pitch DEG --altitude M --clearance M --buildings PER_1000M2 --heave M --vibration DEG --texture IMAGE...]";

double ParseNumber(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size()) {
    throw fwslam::Error("fw_synth: " + flag + " expects a number, got '" + text + "'");
  }
  return value;
}

int ParseInt(const std::string& flag, const std::string& text) {
  const double value = ParseNumber(flag, text);
  if (value != static_cast<double>(static_cast<long long>(value)) || std::abs(value) > 1e9) {
    throw fwslam::Error("fw_synth: " + flag + " expects an integer, got '" + text + "'");
  }
  return static_cast<int>(value);
}

// "a:b:c..." into exactly `count` numbers.
std::vector<double> ParseList(const std::string& flag, const std::string& text, size_t count) {
  std::vector<double> values;
  size_t start = 0;
  while (true) {
    const size_t colon = text.find(':', start);
    values.push_back(ParseNumber(flag, text.substr(start, colon - start)));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (values.size() != count) {
    throw fwslam::Error("fw_synth: " + flag + " expects " + std::to_string(count) + " numbers separated by ':', got '" +
                        text + "'");
  }
  return values;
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
        const std::string& text = value();
        const size_t colon = text.find(':');
        if (colon == std::string::npos) throw fwslam::Error("fw_synth: --flap-hz expects A:B, got '" + text + "'");
        options.flap_hz_min = ParseNumber(flag, text.substr(0, colon));
        options.flap_hz_max = ParseNumber(flag, text.substr(colon + 1));
      } else if (flag == "--flap-drift-period") {
        options.flap_drift_period_s = ParseNumber(flag, value());
      } else if (flag == "--focal-ratio") {
        options.focal_ratio = ParseNumber(flag, value());
      } else if (flag == "--distortion") {
        const std::vector<double> d = ParseList(flag, value(), 5);
        options.k1 = d[0], options.k2 = d[1], options.p1 = d[2], options.p2 = d[3], options.k3 = d[4];
      } else if (flag == "--pitch") {
        options.camera_pitch_deg = ParseNumber(flag, value());
      } else if (flag == "--altitude") {
        options.altitude_m = ParseNumber(flag, value());
      } else if (flag == "--clearance") {
        options.object_clearance_m = ParseNumber(flag, value());
      } else if (flag == "--buildings") {
        options.building_density = ParseNumber(flag, value());
      } else if (flag == "--heave") {
        options.flap_heave_m = ParseNumber(flag, value());
      } else if (flag == "--vibration") {
        options.vibration_deg = ParseNumber(flag, value());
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
