#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "../testing/error_message.h"
#include "fwslam/core/error.h"
#include "fwslam/config/settings_reader.h"

namespace fwslam {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(FWSLAM_TEST_DATA_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(SettingsReader, ReadsTypedValuesAndReportsEveryProblem) {
  const std::string path = WriteTemp("reader.yaml",
                                     "%YAML:1.0\n"
                                     "Camera.fx: 500.5\n"
                                     "Camera.width: 640\n"
                                     "Camera.type: \"PinHole\"\n"
                                     "Flag.on: 1\n"
                                     "Bad.range: 99\n"
                                     "Bad.type: \"text\"\n"
                                     "Typo.key: 3\n");
  SettingsReader reader(path);
  double fx = 0;
  int width = 0, range = 0;
  bool on = false;
  std::string type;
  double number = 7;
  EXPECT_TRUE(reader.ReadRequired("Camera.fx", &fx, 0.0, 1e5));
  EXPECT_TRUE(reader.Read("Camera.width", &width, 1, 10000));
  EXPECT_TRUE(reader.Read("Camera.type", &type, {"PinHole", "KannalaBrandt8"}));
  EXPECT_TRUE(reader.Read("Flag.on", &on));
  EXPECT_FALSE(reader.Read("Bad.range", &range, 0, 10));
  EXPECT_FALSE(reader.Read("Bad.type", &number));
  EXPECT_FALSE(reader.ReadRequired("Camera.fy", &fx));
  EXPECT_EQ(fx, 500.5);
  EXPECT_EQ(width, 640);
  EXPECT_EQ(type, "PinHole");
  EXPECT_TRUE(on);
  EXPECT_EQ(number, 7);  // Untouched on error.
  ASSERT_EQ(reader.Errors().size(), 3u);
  EXPECT_EQ(reader.UnknownKeys(), std::vector<std::string>{"Typo.key"});
  try {
    reader.ThrowIfErrors();
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos);
    EXPECT_NE(message.find("key 'Bad.range': value 99 must be in [0, 10]"), std::string::npos);
    EXPECT_NE(message.find("key 'Bad.type': expected a number"), std::string::npos);
    EXPECT_NE(message.find("key 'Camera.fy': required key is missing"), std::string::npos);
  }
}

TEST(SettingsReader, MissingAndMalformedFilesNameTheFile) {
  EXPECT_THROW(
      {
        try {
          SettingsReader reader("/nonexistent/settings.yaml");
        } catch (const Error& e) {
          EXPECT_STREQ(e.what(), "/nonexistent/settings.yaml: cannot open settings file");
          throw;
        }
      },
      Error);
  const std::string path = WriteTemp("malformed.yaml", "%YAML:1.0\nCamera.fx: [1, 2\n");
  try {
    SettingsReader reader(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": not a valid OpenCV YAML settings file (line 2: Missing , between the elements)");
  }
  // Issue #20 (found by fuzz_settings): files that parse but hold no keys, and an empty one.
  const std::string list = WriteTemp("list.yaml", "%YAML:1.0\n- Camera.fx\n- 500\n");
  EXPECT_EQ(test::ErrorMessage([&] { SettingsReader reader(list); }),
            list + ": not a settings file: its top level is not a map of keys");
  // OpenCV's own parser throws std::length_error on a nested key without a name.
  const std::string nameless = WriteTemp("nameless.yaml", "%YAML:1.0\nA:\n   rows: 1\n   : x\n");
  EXPECT_EQ(test::ErrorMessage([&] { SettingsReader reader(nameless); }),
            nameless + ": not a valid OpenCV YAML settings file (OpenCV's parser failed on it: basic_string::_M_create)");
  const std::string empty = WriteTemp("empty.yaml", "");
  EXPECT_EQ(test::ErrorMessage([&] { SettingsReader reader(empty); }), empty + ": the settings file is empty");
}

}  // namespace
}  // namespace fwslam
