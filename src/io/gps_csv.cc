#include "fwslam/io/gps_csv.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fwslam/core/error.h"
#include "fwslam/core/quoted.h"

namespace fwslam {
namespace {

enum Role { kTime = 0, kLatitude, kLongitude, kAltitude, kRoleCount };

const char* RoleName(int role) {
  static const std::array<const char*, kRoleCount> names = {"timestamp", "latitude", "longitude",
                                                            "altitude"};
  return names[role];
}

// Header names accepted for each role, lower case.
const std::vector<std::string>& RoleAliases(int role) {
  static const std::array<std::vector<std::string>, kRoleCount> aliases = {
      std::vector<std::string>{"timestamp", "time", "t"},
      std::vector<std::string>{"lat", "latitude"},
      std::vector<std::string>{"lon", "lng", "longitude"},
      std::vector<std::string>{"alt", "altitude", "height"}};
  return aliases[role];
}

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r\n");
  return s.substr(begin, end - begin + 1);
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Comma-separated fields are trimmed (so ", " works); otherwise runs of
// whitespace separate fields.
std::vector<std::string> SplitFields(const std::string& line, bool comma) {
  std::vector<std::string> fields;
  if (comma) {
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) fields.push_back(Trim(field));
    if (!line.empty() && line.back() == ',') fields.push_back("");
  } else {
    std::istringstream ss(line);
    std::string field;
    while (ss >> field) fields.push_back(field);
  }
  return fields;
}

// Parses the whole of `text` as a finite number.
bool ParseNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(parsed)) return false;
  *value = parsed;
  return true;
}

std::string Where(int line) { return "line " + std::to_string(line); }

std::string Where(int line, int column, const std::string& header) {
  return Where(line) + ", column " + std::to_string(column + 1) + " (" + Quoted(header) + ")";
}

struct HeaderColumn {
  std::string name;  // normalised: lower case, no '#', no unit
  std::string unit;  // text inside [] or (), lower case, may be empty
};

// "#Timestamp [ns]" -> {"timestamp", "ns"}.
HeaderColumn NormalizeColumn(const std::string& field) {
  std::string text = Trim(field);
  while (!text.empty() && text.front() == '#') text.erase(text.begin());
  HeaderColumn column;
  const auto open = text.find_first_of("[(");
  if (open != std::string::npos) {
    const auto close = text.find_first_of("])", open);
    column.unit = Lower(Trim(
        text.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1)));
    text = text.substr(0, open);
  }
  column.name = Lower(Trim(text));
  return column;
}

struct Header {
  std::array<int, kRoleCount> column{{-1, -1, -1, -1}};
  std::vector<std::string> names;  // as written, for messages
  std::string time_unit;
  bool comma = false;
  int line = 0;
  std::string duplicate;  // the first role named twice, as an error message
};

// Assigns columns to roles (the first of duplicates wins; CheckHeaderComplete
// reports them); returns how many roles were named.
int MatchHeader(const std::string& text, int line, Header* header) {
  header->comma = text.find(',') != std::string::npos;
  header->names = SplitFields(text, header->comma);
  header->line = line;
  header->column.fill(-1);
  header->duplicate.clear();
  for (int c = 0; c < static_cast<int>(header->names.size()); ++c) {
    const HeaderColumn column = NormalizeColumn(header->names[c]);
    for (int role = 0; role < kRoleCount; ++role) {
      const auto& aliases = RoleAliases(role);
      if (std::find(aliases.begin(), aliases.end(), column.name) == aliases.end()) continue;
      if (header->column[role] >= 0) {
        if (header->duplicate.empty()) {
          header->duplicate = "columns " + std::to_string(header->column[role] + 1) + " and " +
                              std::to_string(c + 1) + " both name the " + RoleName(role);
        }
        continue;
      }
      header->column[role] = c;
      if (role == kTime) header->time_unit = column.unit;
    }
  }
  return static_cast<int>(
      std::count_if(header->column.begin(), header->column.end(), [](int c) { return c >= 0; }));
}

void CheckHeaderComplete(const std::string& name, const Header& header) {
  if (!header.duplicate.empty())
    ThrowInputError(name, Where(header.line) + ": " + header.duplicate);
  for (int role = 0; role < kRoleCount; ++role) {
    if (header.column[role] >= 0) continue;
    std::string looked, found;
    for (const auto& alias : RoleAliases(role)) looked += (looked.empty() ? "" : "/") + alias;
    for (const auto& column : header.names) found += (found.empty() ? "" : ", ") + Quoted(column);
    ThrowInputError(name, Where(header.line) + ": no " + RoleName(role) + " column (" + looked +
                              ") among the header's columns: " + found);
  }
}

double SecondsPerTick(const std::string& name, const Header& header, const std::vector<double>& t,
                      const GpsCsvOptions& options) {
  const std::string& unit = header.time_unit;
  if (unit == "s" || unit == "sec") return 1.0;
  if (unit == "ms") return 1e-3;
  if (unit == "us") return 1e-6;
  if (unit == "ns") return 1e-9;
  if (!unit.empty()) {
    ThrowInputError(
        name, Where(header.line) + ": timestamp unit '" + Quoted(unit) + "' is not one of s, ms, us, ns");
  }
  double max_abs = 0.0;
  for (double value : t) max_abs = std::max(max_abs, std::abs(value));
  std::vector<double> steps;
  for (size_t i = 1; i < t.size(); ++i) steps.push_back(t[i] - t[i - 1]);
  double median_step = 0.0;
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    median_step = steps[steps.size() / 2];
  }
  const bool nanoseconds =
      max_abs >= options.ns_min_abs_value || median_step >= options.ns_min_median_step;
  return nanoseconds ? 1e-9 : 1.0;
}

// Lines without a UTF-8 byte order mark (spreadsheet exports start with one).
std::vector<std::string> ReadLines(std::istream& in) {
  static const std::string kByteOrderMark = "\xEF\xBB\xBF";
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  if (!lines.empty() && lines.front().rfind(kByteOrderMark, 0) == 0) {
    lines.front().erase(0, kByteOrderMark.size());
  }
  return lines;
}

std::ifstream OpenOrThrow(const std::string& path) {
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    ThrowInputError(path, "is a directory, not a file");
  }
  std::ifstream in(path);
  if (!in) ThrowInputError(path, "cannot open file for reading");
  return in;
}

}  // namespace

void GpsCsvOptions::Check() const {
  if (!(ns_min_abs_value > 0.0)) ThrowInputError("GpsCsvOptions", "ns_min_abs_value must be > 0");
  if (!(ns_min_median_step > 0.0)) {
    ThrowInputError("GpsCsvOptions", "ns_min_median_step must be > 0");
  }
}

std::vector<GeodeticFix> ParseGpsCsv(std::istream& in, const std::string& name,
                                     const GpsCsvOptions& options) {
  options.Check();
  const std::vector<std::string> lines = ReadLines(in);
  Header header;
  bool have_header = false;
  std::vector<GeodeticFix> fixes;
  std::vector<double> raw_t;
  std::vector<int> fix_lines;
  for (size_t i = 0; i < lines.size(); ++i) {
    const int line = static_cast<int>(i) + 1;
    const std::string text = Trim(lines[i]);
    if (text.empty()) continue;
    if (!have_header) {
      if (text.front() == '#') {
        // "# t is GPS time" is a comment, "#timestamp [ns],lat,..." a header.
        constexpr int kMinHeaderRolesInComment = 2;
        have_header = MatchHeader(text, line, &header) >= kMinHeaderRolesInComment;
        if (have_header) CheckHeaderComplete(name, header);
        continue;
      }
      MatchHeader(text, line, &header);
      double unused = 0.0;
      const bool all_numeric =
          std::all_of(header.names.begin(), header.names.end(),
                      [&](const std::string& f) { return ParseNumber(f, &unused); });
      if (all_numeric) {
        ThrowInputError(name, Where(line) +
                                  ": no header line naming the columns (e.g. "
                                  "'timestamp,latitude,longitude,altitude')");
      }
      CheckHeaderComplete(name, header);
      have_header = true;
      continue;
    }
    if (text.front() == '#') continue;
    const std::vector<std::string> fields = SplitFields(text, header.comma);
    const int needed = *std::max_element(header.column.begin(), header.column.end()) + 1;
    if (static_cast<int>(fields.size()) < needed) {
      ThrowInputError(name, Where(line) + ": expected at least " + std::to_string(needed) +
                                " fields, found " + std::to_string(fields.size()));
    }
    std::array<double, kRoleCount> value{};
    for (int role = 0; role < kRoleCount; ++role) {
      const int c = header.column[role];
      if (!ParseNumber(fields[c], &value[role])) {
        ThrowInputError(name,
                        Where(line, c, header.names[c]) + ": '" + Quoted(fields[c]) + "' is not a number");
      }
    }
    if (std::abs(value[kLatitude]) > 90.0) {
      ThrowInputError(
          name, Where(line, header.column[kLatitude], header.names[header.column[kLatitude]]) +
                    ": latitude " + Quoted(fields[header.column[kLatitude]]) + " is outside [-90, 90]");
    }
    if (std::abs(value[kLongitude]) > 180.0) {
      ThrowInputError(
          name, Where(line, header.column[kLongitude], header.names[header.column[kLongitude]]) +
                    ": longitude " + Quoted(fields[header.column[kLongitude]]) + " is outside [-180, 180]");
    }
    if (!raw_t.empty() && !(value[kTime] > raw_t.back())) {
      ThrowInputError(name, Where(line) + ": timestamp " + Quoted(fields[header.column[kTime]]) +
                                " is not after the previous fix's (line " +
                                std::to_string(fix_lines.back()) + ")");
    }
    raw_t.push_back(value[kTime]);
    fix_lines.push_back(line);
    fixes.push_back({value[kTime], value[kLatitude], value[kLongitude], value[kAltitude]});
  }
  if (!have_header) ThrowInputError(name, "empty file: no header and no GPS fixes");
  if (fixes.empty()) {
    ThrowInputError(name,
                    "no GPS fixes after the header (line " + std::to_string(header.line) + ")");
  }
  const double scale = SecondsPerTick(name, header, raw_t, options);
  for (size_t i = 0; i < fixes.size(); ++i) {
    fixes[i].t_s *= scale;
    // Two ticks a double cannot tell apart once in seconds (a ns clock near 1e18).
    if (i > 0 && !(fixes[i].t_s > fixes[i - 1].t_s)) {
      ThrowInputError(name, Where(fix_lines[i]) + ": timestamp is not after the previous fix's (line " +
                                std::to_string(fix_lines[i - 1]) + ") once converted to seconds");
    }
  }
  return fixes;
}

std::vector<GeodeticFix> ReadGpsCsv(const std::string& path, const GpsCsvOptions& options) {
  std::ifstream in = OpenOrThrow(path);
  return ParseGpsCsv(in, path, options);
}

std::vector<EnuSample> ParseEnuTrack(std::istream& in, const std::string& name) {
  constexpr int kFields = 4;  // t east north up
  const std::vector<std::string> lines = ReadLines(in);
  std::vector<EnuSample> samples;
  int previous_line = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    const int line = static_cast<int>(i) + 1;
    const std::string text = Trim(lines[i]);
    if (text.empty() || text.front() == '#') continue;
    const std::vector<std::string> fields = SplitFields(text, text.find(',') != std::string::npos);
    if (static_cast<int>(fields.size()) < kFields) {
      ThrowInputError(name, Where(line) + ": expected at least 4 fields (t east north up), found " +
                                std::to_string(fields.size()));
    }
    std::array<double, kFields> value{};
    for (int c = 0; c < kFields; ++c) {
      static const std::array<const char*, kFields> names = {"t", "east", "north", "up"};
      if (!ParseNumber(fields[c], &value[c])) {
        ThrowInputError(name, Where(line, c, names[c]) + ": '" + Quoted(fields[c]) + "' is not a number");
      }
    }
    if (!samples.empty() && !(value[0] > samples.back().t_s)) {
      ThrowInputError(name, Where(line) + ": timestamp " + Quoted(fields[0]) +
                                " is not after the previous sample's (line " +
                                std::to_string(previous_line) + ")");
    }
    previous_line = line;
    samples.push_back({value[0], Vec3(value[1], value[2], value[3])});
  }
  if (samples.empty()) ThrowInputError(name, "no samples (expected lines 't east north up')");
  return samples;
}

std::vector<EnuSample> ReadEnuTrack(const std::string& path) {
  std::ifstream in = OpenOrThrow(path);
  return ParseEnuTrack(in, path);
}

}  // namespace fwslam
