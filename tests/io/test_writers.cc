// The writers behind mono_fw's outputs: JsonWriter (stats.json) and
// WritePointCloudPly (MapPoints.ply). Exact text for a known document, a
// strict parser (Python's json) reading back every value bit for bit, and the
// errors for misuse and unwritable files.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "../app/app_test_helpers.h"
#include "../testing/error_message.h"
#include "fwslam/io/atomic_file.h"
#include "fwslam/io/json_writer.h"
#include "fwslam/io/ply_writer.h"

namespace fwslam::test {
namespace {

TEST(JsonWriter, CompactDocumentIsExact) {
  std::ostringstream text;
  JsonWriter json(text, 0);
  json.BeginObject()
      .Field("name", "a \"quoted\"\\path\n\ttab\x01")
      .Field("count", 3)
      .Field("negative", -7L)
      .Field("big", static_cast<unsigned long long>(18446744073709551615ULL))
      .Field("ratio", 0.25)
      .Field("nan", std::nan(""))
      .Field("inf", std::numeric_limits<double>::infinity())
      .Field("yes", true)
      .Field("no", false);
  json.Key("none").Null();
  json.Key("list").BeginArray().Value(1).Value(2.5).BeginObject().EndObject().BeginArray().EndArray().EndArray();
  json.EndObject();
  EXPECT_TRUE(json.Complete());
  EXPECT_EQ(text.str(),
            "{\"name\":\"a \\\"quoted\\\"\\\\path\\n\\ttab\\u0001\",\"count\":3,\"negative\":-7,"
            "\"big\":18446744073709551615,\"ratio\":0.25,\"nan\":null,\"inf\":null,\"yes\":true,"
            "\"no\":false,\"none\":null,\"list\":[1,2.5,{},[]]}");
}

TEST(JsonWriter, IndentedDocumentIsExact) {
  std::ostringstream text;
  JsonWriter json(text, 2);
  json.BeginObject().Field("a", 1);
  json.Key("b").BeginArray().Value("x").EndArray();
  json.Key("c").BeginObject().EndObject();
  json.EndObject();
  EXPECT_EQ(text.str(), "{\n  \"a\": 1,\n  \"b\": [\n    \"x\"\n  ],\n  \"c\": {}\n}\n");
}

TEST(JsonWriter, StrictParserReadsEveryValueBack) {
  const std::string dir = FreshDir("json_writer");
  const std::string file = dir + "/doc.json";
  const double third = 1.0 / 3.0;
  const double tiny = 4.9406564584124654e-324;  // Smallest subnormal.
  const double large = 1.7976931348623157e308;
  {
    std::ofstream out(file);
    JsonWriter json(out);
    json.BeginObject().Field("third", third).Field("tiny", tiny).Field("large", large);
    json.Field("text", "caf\xc3\xa9 \"x\"");
    json.Key("values").BeginArray().Value(-1).Value(0.1).EndArray();
    json.EndObject();
  }
  const std::vector<std::string> values =
      JsonQuery(file, {"third", "tiny", "large", "text", "values.#", "values.1"}, dir);
  EXPECT_EQ(std::stod(values[0]), third);
  EXPECT_EQ(std::strtod(values[1].c_str(), nullptr), tiny);  // stod rejects subnormals.
  EXPECT_EQ(std::stod(values[2]), large);
  EXPECT_EQ(values[3], "\"caf\\u00e9 \\\"x\\\"\"");
  EXPECT_EQ(values[4], "2");
  EXPECT_EQ(values[5], "0.1");
}

TEST(JsonWriter, MisuseThrows) {
  std::ostringstream text;
  {
    JsonWriter json(text);
    json.BeginObject();
    try {
      json.Value(1);
      FAIL() << "no throw";
    } catch (const Error& e) {
      EXPECT_STREQ(e.what(), "JsonWriter: a value without a key in an object");
    }
  }
  {
    JsonWriter json(text);
    json.BeginArray();
    EXPECT_THROW(json.Key("k"), Error);
    EXPECT_THROW(json.EndObject(), Error);
    EXPECT_FALSE(json.Complete());
  }
  {
    JsonWriter json(text);
    json.BeginObject().Key("k");
    EXPECT_THROW(json.Key("l"), Error);
    EXPECT_THROW(json.EndObject(), Error);
  }
  {
    JsonWriter json(text);
    json.Value(1);
    EXPECT_TRUE(json.Complete());
    EXPECT_THROW(json.Value(2), Error);
  }
  EXPECT_THROW(JsonWriter(text, -1), Error);
}

TEST(PlyWriter, PointsReadBackExactly) {
  const std::string dir = FreshDir("ply_writer");
  const std::string file = dir + "/points.ply";
  const std::vector<Vec3> points = {{0.1, -2.0 / 3.0, 1e-9}, {123456.789, 0.0, -0.0}, {1.0 / 7.0, 3e10, -5.5}};
  WritePointCloudPly(file, points, "three points");
  const std::string text = ReadText(file);
  EXPECT_EQ(text.rfind("ply\nformat ascii 1.0\ncomment three points\nelement vertex 3\n"
                       "property double x\nproperty double y\nproperty double z\nend_header\n",
                       0),
            0u);
  const std::vector<Vec3> read = ReadPlyPoints(file);
  ASSERT_EQ(read.size(), points.size());
  for (size_t i = 0; i < points.size(); ++i) EXPECT_EQ(read[i], points[i]) << "point " << i;

  WritePointCloudPly(file, {});
  EXPECT_TRUE(ReadPlyPoints(file).empty());
}

TEST(PlyWriter, ErrorsNameTheFile) {
  const std::string dir = FreshDir("ply_writer_errors");
  const std::string file = dir + "/points.ply";
  try {
    WritePointCloudPly(file, {Vec3(0, 0, 0), Vec3(1, std::nan(""), 0)});
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), file + ": point 1 is not finite");
  }
  const std::string unwritable = dir + "/missing_folder/points.ply";
  try {
    WritePointCloudPly(unwritable, {Vec3(0, 0, 0)});
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), unwritable + ": cannot open for writing (No such file or directory)");
  }
}

// Every output goes through WriteFileAtomically: the file is the old one or
// the whole new one, and a failed write leaves no temporary file behind.
TEST(WriteFileAtomically, ReplacesTheFileWholeAndLeavesNothingOnFailure) {
  const std::string dir = FreshDir("atomic_file");
  const std::string path = dir + "/out.txt";
  WriteFileAtomically(path, std::string("first version\n"));
  WriteFileAtomically(path, std::string("second\n"));
  EXPECT_EQ(ReadText(path), "second\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const std::string part1 = "head ", part2 = "tail";
  WriteFileAtomically(path, {ByteSpan{part1.data(), part1.size()}, ByteSpan{part2.data(), part2.size()}});
  EXPECT_EQ(ReadText(path), "head tail");

  // A folder where the file should go: the rename fails, the folder stays, no temporary file.
  const std::string folder = dir + "/a_folder";
  std::filesystem::create_directories(folder);
  EXPECT_EQ(ErrorMessage([&] { WriteFileAtomically(folder, std::string("x")); }),
            folder + ": cannot replace the file (Is a directory)");
  EXPECT_TRUE(std::filesystem::is_directory(folder));
  EXPECT_FALSE(std::filesystem::exists(folder + ".tmp"));
  const std::string missing = dir + "/missing/out.txt";
  EXPECT_EQ(ErrorMessage([&] { WriteFileAtomically(missing, std::string("x")); }),
            missing + ": cannot open for writing (No such file or directory)");
}

}  // namespace
}  // namespace fwslam::test
