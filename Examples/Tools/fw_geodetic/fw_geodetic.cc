// fw_geodetic: WGS84 <-> local ENU (east, north, up; metres) with
// GeographicLib::LocalCartesian, for scripts/evaluate_ate.py and its tests.
//
//   fw_geodetic to-enu GPS.csv [--origin LAT,LON,ALT] [--out FILE]
//       GPS CSV (see gps_csv.h) -> lines "t east north up" (t in seconds),
//       relative to the first fix unless --origin is given. A comment line
//       "# origin LAT LON ALT" records the origin used.
//   fw_geodetic to-geodetic ENU.txt --origin LAT,LON,ALT [--out FILE] [--ns]
//       lines "t east north up ..." -> CSV "timestamp,latitude,longitude,altitude"
//       (timestamps in seconds, or integer nanoseconds with --ns).
//
// Exit codes: 0 success, 2 bad arguments or bad input (one line on stderr).

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "fwslam/core/error.h"
#include "fwslam/io/atomic_file.h"
#include "fwslam/io/gps_csv.h"

namespace fwslam {
namespace {

constexpr int kExitInputError = 2;
// Output precision: 1e-12 deg is ~0.1 um on the ground, 1e-6 m is 1 um, and
// timestamps keep nanoseconds.
constexpr int kDegreeDecimals = 12;
constexpr int kMetreDecimals = 6;
constexpr int kSecondDecimals = 9;
constexpr double kNanosecondsPerSecond = 1e9;

const char kUsage[] =
    "usage: fw_geodetic to-enu GPS.csv [--origin LAT,LON,ALT] [--out FILE]\n"
    "       fw_geodetic to-geodetic ENU.txt --origin LAT,LON,ALT [--out FILE] [--ns]";

struct Arguments {
  std::string command;
  std::string input;
  std::optional<GeodeticFix> origin;
  std::string out;
  bool nanoseconds = false;
  bool help = false;
};

GeodeticFix ParseOrigin(const std::string& text) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string field;
  while (std::getline(ss, field, ',')) {
    char* end = nullptr;
    const double value = std::strtod(field.c_str(), &end);
    if (field.empty() || *end != '\0' || !std::isfinite(value)) {
      ThrowInputError("--origin", "'" + text + "' is not LAT,LON,ALT");
    }
    values.push_back(value);
  }
  if (values.size() != 3) ThrowInputError("--origin", "'" + text + "' is not LAT,LON,ALT");
  if (std::abs(values[0]) > 90.0 || std::abs(values[1]) > 180.0) {
    ThrowInputError("--origin", "'" + text +
                                    "' has a latitude outside [-90, 90] or a longitude "
                                    "outside [-180, 180]");
  }
  GeodeticFix origin;
  origin.latitude_deg = values[0];
  origin.longitude_deg = values[1];
  origin.altitude_m = values[2];
  return origin;
}

Arguments ParseArguments(int argc, char** argv) {
  Arguments args;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) ThrowInputError(arg, "needs a value (see --help)");
      return argv[++i];
    };
    if (arg == "--origin") {
      args.origin = ParseOrigin(value());
    } else if (arg == "--out") {
      args.out = value();
    } else if (arg == "--ns") {
      args.nanoseconds = true;
    } else if (arg == "-h" || arg == "--help") {
      args.help = true;
      return args;
    } else if (!arg.empty() && arg.front() == '-') {
      ThrowInputError(arg, "unknown option (see --help)");
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2) {
    ThrowInputError("arguments", "expected a command and one file (see --help)");
  }
  args.command = positional[0];
  args.input = positional[1];
  if (args.command != "to-enu" && args.command != "to-geodetic") {
    ThrowInputError(args.command, "unknown command (to-enu or to-geodetic)");
  }
  if (args.command == "to-geodetic" && !args.origin) {
    ThrowInputError("to-geodetic", "needs --origin LAT,LON,ALT");
  }
  if (args.command == "to-enu" && args.nanoseconds) {
    ThrowInputError("--ns", "only applies to to-geodetic");
  }
  return args;
}

void WriteEnu(const std::vector<GeodeticFix>& fixes, const GeodeticFix& origin,
              const std::string& input, std::ostream& out) {
  const GeographicLib::LocalCartesian enu(origin.latitude_deg, origin.longitude_deg,
                                          origin.altitude_m, GeographicLib::Geocentric::WGS84());
  char buffer[256];
  out << "# fw_geodetic to-enu: local ENU in metres from " << input << "\n";
  std::snprintf(buffer, sizeof(buffer), "# origin %.*f %.*f %.*f\n", kDegreeDecimals,
                origin.latitude_deg, kDegreeDecimals, origin.longitude_deg, kMetreDecimals,
                origin.altitude_m);
  out << buffer << "# t east north up\n";
  for (const auto& fix : fixes) {
    double east = 0.0, north = 0.0, up = 0.0;
    enu.Forward(fix.latitude_deg, fix.longitude_deg, fix.altitude_m, east, north, up);
    std::snprintf(buffer, sizeof(buffer), "%.*f %.*f %.*f %.*f\n", kSecondDecimals, fix.t_s,
                  kMetreDecimals, east, kMetreDecimals, north, kMetreDecimals, up);
    out << buffer;
  }
}

void WriteGeodetic(const std::vector<EnuSample>& samples, const GeodeticFix& origin,
                   bool nanoseconds, std::ostream& out) {
  const GeographicLib::LocalCartesian enu(origin.latitude_deg, origin.longitude_deg,
                                          origin.altitude_m, GeographicLib::Geocentric::WGS84());
  char buffer[256];
  out << "timestamp,latitude,longitude,altitude\n";
  for (const auto& sample : samples) {
    double latitude = 0.0, longitude = 0.0, altitude = 0.0;
    enu.Reverse(sample.enu_m.x(), sample.enu_m.y(), sample.enu_m.z(), latitude, longitude,
                altitude);
    if (nanoseconds) {
      std::snprintf(buffer, sizeof(buffer), "%lld",
                    static_cast<long long>(std::llround(sample.t_s * kNanosecondsPerSecond)));
    } else {
      std::snprintf(buffer, sizeof(buffer), "%.*f", kSecondDecimals, sample.t_s);
    }
    out << buffer;
    std::snprintf(buffer, sizeof(buffer), ",%.*f,%.*f,%.*f\n", kDegreeDecimals, latitude,
                  kDegreeDecimals, longitude, kMetreDecimals, altitude);
    out << buffer;
  }
}

void Run(const Arguments& args) {
  if (args.help) {
    std::cout << kUsage << "\n";
    return;
  }
  // --out is built in memory and written atomically like every output
  // (io/atomic_file.h): a full disk leaves the previous file, never half of one.
  std::ostringstream file;
  std::ostream& out = args.out.empty() ? std::cout : file;
  if (args.command == "to-enu") {
    const std::vector<GeodeticFix> fixes = ReadGpsCsv(args.input);
    WriteEnu(fixes, args.origin ? *args.origin : fixes.front(), args.input, out);
  } else {
    WriteGeodetic(ReadEnuTrack(args.input), *args.origin, args.nanoseconds, out);
  }
  if (!args.out.empty()) {
    WriteFileAtomically(args.out, file.str());
    return;
  }
  out.flush();
  if (!out) ThrowInputError("stdout", "write failed");
}

}  // namespace
}  // namespace fwslam

int main(int argc, char** argv) {
  try {
    fwslam::Run(fwslam::ParseArguments(argc, argv));
  } catch (const std::exception& e) {
    std::cerr << "fw_geodetic: " << e.what() << "\n";
    return fwslam::kExitInputError;
  }
  return 0;
}
