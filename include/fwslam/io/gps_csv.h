#pragma once
// Readers for GPS logs (CSV with a header naming the columns) and local ENU
// tracks (`t east north up`, fw_geodetic's own output).
//
// GPS CSV: the first non-comment line is the header; a '#' line before it is
// the header if it names two of the columns below (EuRoC's "#timestamp [ns],..."),
// otherwise a comment. Column names are matched case-insensitively after
// stripping '#' and a bracketed unit: timestamp/time/t, lat/latitude,
// lon/lng/longitude, alt/altitude/height; other columns are ignored. Fields are
// comma separated if the header has a comma, else whitespace separated.
// Timestamps are seconds or nanoseconds: a unit in the header ("[ns]", "[s]")
// decides, else the values' magnitude (GpsCsvOptions). Every problem throws
// fwslam::Error naming the file, and the line and column where one applies.

#include <istream>
#include <string>
#include <vector>

#include "fwslam/core/types.h"

namespace fwslam {

/// One GPS fix: WGS84 latitude/longitude in degrees, ellipsoidal height in metres.
struct GeodeticFix {
  double t_s = 0.0;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;
};

/// One sample of a local ENU track (metres, relative to the ENU origin).
struct EnuSample {
  double t_s = 0.0;
  Vec3 enu_m = Vec3::Zero();
};

struct GpsCsvOptions {
  // A timestamp column without a unit is in nanoseconds if any |value| reaches
  // this (s would be the year 5138 in Unix time) ...
  double ns_min_abs_value = 1e11;
  // ... or if its median step between fixes reaches this (a GPS fix per
  // 1e5 s, about a day, is no log; a relative ns clock starting at 0 is).
  double ns_min_median_step = 1e5;

  /// Throws Error if a threshold is not positive.
  void Check() const;
};

/// Reads a GPS CSV file; `name` in errors is the path.
std::vector<GeodeticFix> ReadGpsCsv(const std::string& path, const GpsCsvOptions& options = {});
/// Parses GPS CSV text from a stream; `name` is used in error messages.
std::vector<GeodeticFix> ParseGpsCsv(std::istream& in, const std::string& name,
                                     const GpsCsvOptions& options = {});

/// Reads `t east north up` lines (whitespace or comma separated, '#' comments,
/// extra columns ignored so a TUM file works too); t in seconds.
std::vector<EnuSample> ReadEnuTrack(const std::string& path);
std::vector<EnuSample> ParseEnuTrack(std::istream& in, const std::string& name);

}  // namespace fwslam
