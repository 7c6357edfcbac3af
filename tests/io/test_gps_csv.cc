// fw_geodetic's readers (Examples/Tools/fw_geodetic/gps_csv.h): timestamp units,
// column matching, and the ENU track reader that scripts do not exercise.

#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <sstream>
#include <string>

#include "fwslam/core/error.h"
#include "fwslam/io/gps_csv.h"

#include "../testing/error_message.h"

namespace fwslam {
namespace {

std::vector<GeodeticFix> Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseGpsCsv(in, "gps.csv");
}

std::string ParseError(const std::string& text) {
  return test::ErrorMessage([&] { Parse(text); });
}

std::string EnuError(const std::string& text) {
  std::istringstream in(text);
  return test::ErrorMessage([&] { ParseEnuTrack(in, "enu.txt"); });
}

TEST(GpsCsv, ReadsColumnsByNameInAnyOrder) {
  const auto fixes = Parse(
      "alt, lon ,speed,Latitude,#ignored,TIME\n"
      "400.5,8.25,3,47.5,x,12.5\n"
      "401.5,8.5,3,47.75,y,13.0\n");
  ASSERT_EQ(fixes.size(), 2u);
  EXPECT_DOUBLE_EQ(fixes[1].t_s, 13.0);
  EXPECT_DOUBLE_EQ(fixes[1].latitude_deg, 47.75);
  EXPECT_DOUBLE_EQ(fixes[1].longitude_deg, 8.5);
  EXPECT_DOUBLE_EQ(fixes[1].altitude_m, 401.5);
}

TEST(GpsCsv, TimestampUnits) {
  // Unix seconds stay seconds; Unix nanoseconds are detected by magnitude.
  EXPECT_DOUBLE_EQ(Parse("t lat lon alt\n1700000000.5 1 2 3\n1700000001.5 1 2 3\n")[1].t_s,
                   1700000001.5);
  EXPECT_NEAR(Parse("t lat lon alt\n1700000000500000000 1 2 3\n")[0].t_s, 1700000000.5, 1e-6);
  // A relative nanosecond clock is detected by its step (0.1 s = 1e8 ns).
  EXPECT_DOUBLE_EQ(Parse("t lat lon alt\n0 1 2 3\n100000000 1 2 3\n200000000 1 2 3\n")[2].t_s, 0.2);
  // Relative seconds at 10 Hz stay seconds.
  EXPECT_DOUBLE_EQ(Parse("t lat lon alt\n0 1 2 3\n0.1 1 2 3\n")[1].t_s, 0.1);
  // An explicit unit wins over detection.
  EXPECT_DOUBLE_EQ(Parse("timestamp [ms],lat,lon,alt\n1500,1,2,3\n")[0].t_s, 1.5);
  EXPECT_DOUBLE_EQ(Parse("#timestamp [s],lat,lon,alt\n1e12,1,2,3\n")[0].t_s, 1e12);
}

TEST(GpsCsv, ByteOrderMarkIsIgnored) {
  EXPECT_DOUBLE_EQ(Parse("\xEF\xBB\xBFtimestamp,lat,lon,alt\n1,2,3,4\n")[0].latitude_deg, 2.0);
}

TEST(GpsCsv, CommentLinesBeforeTheHeader) {
  const auto fixes =
      Parse("# recorded by U-Dove\n# t is GPS time\n#\n\ntime,lat,lon,alt\n# fix\n1,2,3,4\n");
  ASSERT_EQ(fixes.size(), 1u);
  EXPECT_DOUBLE_EQ(fixes[0].altitude_m, 4.0);
}

TEST(GpsCsv, Errors) {
  EXPECT_EQ(ParseError("t,lat,lon,alt\n1,2,3,4,\n2,2,3,\n"),
            "gps.csv: line 3, column 4 (alt): '' is not a number");
  EXPECT_EQ(ParseError("t,lat,lon,alt\n1,2,3,4\n1,2,3,4\n"),
            "gps.csv: line 3: timestamp 1 is not after the previous fix's (line 2)");
  EXPECT_EQ(ParseError("t,lat,lon,alt\n1,2,-180.5,4\n"),
            "gps.csv: line 2, column 3 (lon): longitude -180.5 is outside [-180, 180]");
  EXPECT_EQ(ParseError("latitude longitude altitude\n"),
            "gps.csv: line 1: no timestamp column (timestamp/time/t) among the header's "
            "columns: latitude, longitude, altitude");
  // Two ticks of a nanosecond clock that are one double apart, equal once in seconds (issue #20).
  EXPECT_EQ(ParseError("t [ns],lat,lon,alt\n7.2154003261924246e+19,2,3,4\n7.215400326192425e+19,2,3,4\n"),
            "gps.csv: line 3: timestamp is not after the previous fix's (line 2) once converted to seconds");
  GpsCsvOptions options;
  options.ns_min_median_step = 0.0;
  EXPECT_THROW(options.Check(), Error);
}

TEST(EnuTrack, ReadsTumAndCsvAndRejectsBadLines) {
  std::istringstream in("# t x y z qx qy qz qw\n0.5 1 2 3 0 0 0 1\n1.5,4,5,6\n");
  const auto samples = ParseEnuTrack(in, "enu.txt");
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[1].enu_m, Vec3(4, 5, 6));
  EXPECT_EQ(EnuError("1 2 3\n"),
            "enu.txt: line 1: expected at least 4 fields (t east north up), found 3");
  EXPECT_EQ(EnuError("1 2 north 3\n"),
            "enu.txt: line 1, column 3 (north): 'north' is not a number");
  EXPECT_EQ(EnuError("2 0 0 0\n1 0 0 0\n"),
            "enu.txt: line 2: timestamp 1 is not after the previous sample's (line 1)");
  EXPECT_EQ(EnuError("# empty\n"), "enu.txt: no samples (expected lines 't east north up')");
}

TEST(LocalCartesian, RoundTripIsExactToMicrometres) {
  // What fw_geodetic relies on: Forward(Reverse(enu)) == enu over a few km.
  const GeographicLib::LocalCartesian enu(47.3769, 8.5417, 408.0);
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(1500, -2500, 120), Vec3(-4000, 3000, -50)}) {
    double lat = 0, lon = 0, h = 0, x = 0, y = 0, z = 0;
    enu.Reverse(p.x(), p.y(), p.z(), lat, lon, h);
    enu.Forward(lat, lon, h, x, y, z);
    EXPECT_LT((Vec3(x, y, z) - p).norm(), 1e-6);
  }
}

}  // namespace
}  // namespace fwslam
