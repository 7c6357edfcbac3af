// Cameras by factory: the built-in Camera.type names, an unknown type named
// in one error with the known ones, and a model registered by this test (a
// fake lens with one key of its own) read, resized and described through
// LoadSettings like the built-in ones.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "fwslam/config/settings.h"
#include "fwslam/core/error.h"
#include "fwslam/geometry/camera_factory.h"

#include "../testing/error_message.h"

namespace fwslam {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(FWSLAM_TEST_DATA_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// A pinhole with a "skew" key of its own (Camera.skew / Camera1.skew), in
// (-1, 1); it projects as a plain pinhole: only the parsing matters here.
class FakeSkewCamera final : public CameraModel {
 public:
  FakeSkewCamera(const PinholeIntrinsics& intrinsics, double skew, int width, int height)
      : intrinsics_(intrinsics), skew_(skew) {
    InitPinholeAndSize(intrinsics, width, height);
  }
  static CameraBuilder Parse(CameraKeys& keys) {
    double skew = 0;
    keys.ReadRequired("skew", &skew, -1.0, 1.0);
    return [skew](const PinholeIntrinsics& intrinsics, int width, int height) {
      return std::make_unique<FakeSkewCamera>(intrinsics, skew, width, height);
    };
  }
  std::string Name() const override { return "FakeSkew"; }
  std::string DescribeLens() const override {
    std::ostringstream out;
    out << "skew=" << skew_;
    return out.str();
  }
  const PinholeIntrinsics& Intrinsics() const override { return intrinsics_; }
  Vec2 Project(const Vec3& p_c) const override { return intrinsics_.Project(p_c); }
  Vec3 Unproject(const Vec2& px) const override { return intrinsics_.Unproject(px); }
  std::unique_ptr<CameraModel> Clone() const override { return std::make_unique<FakeSkewCamera>(*this); }
  double Skew() const { return skew_; }

 private:
  PinholeIntrinsics intrinsics_;
  double skew_;
};

CameraFactory WithFake() {
  CameraFactory factory = CameraFactory::BuiltIn();
  factory.Register("FakeSkew", &FakeSkewCamera::Parse);
  return factory;
}

TEST(CameraFactory, BuiltInModelsAreTheOrbSlam3Types) {
  const CameraFactory factory = CameraFactory::BuiltIn();
  EXPECT_EQ(factory.Types(), (std::set<std::string>{"KannalaBrandt8", "PinHole"}));
  EXPECT_TRUE(factory.Knows("PinHole"));
  EXPECT_FALSE(factory.Knows("FakeSkew"));
}

TEST(CameraFactory, UnknownTypeIsOneErrorNamingTheFileAndTheKnownTypes) {
  const std::string path = WriteTemp("unknown_type.yaml",
                                     "%YAML:1.0\nFile.version: \"1.0\"\nCamera.type: \"Rectified\"\n"
                                     "Camera1.fx: 500\nCamera1.fy: 500\nCamera1.cx: 320\nCamera1.cy: 240\n"
                                     "Camera.width: 640\nCamera.height: 480\nCamera.fps: 30\n");
  EXPECT_EQ(test::ErrorMessage([&] { LoadSettings(path); }),
            path + ": key 'Camera.type': value 'Rectified' is not one of: KannalaBrandt8, PinHole");
  // A registered model joins the list.
  EXPECT_EQ(test::ErrorMessage([&] { LoadSettings(path, WithFake()); }),
            path + ": key 'Camera.type': value 'Rectified' is not one of: FakeSkew, KannalaBrandt8, PinHole");
  CameraFactory factory = CameraFactory::BuiltIn();
  EXPECT_EQ(test::ErrorMessage([&] { factory.Register("PinHole", &FakeSkewCamera::Parse); }),
            "CameraFactory: camera type 'PinHole' is registered twice");
}

TEST(CameraFactory, RegisteredModelIsBuiltThroughTheLoader) {
  // Old key style, resized by half: the model reads Camera.skew, the loader
  // scales the pinhole part as for every model.
  const std::string old_style = WriteTemp("fake_old.yaml",
                                          "%YAML:1.0\nCamera.type: \"FakeSkew\"\n"
                                          "Camera.fx: 500\nCamera.fy: 400\nCamera.cx: 319.5\nCamera.cy: 239.5\n"
                                          "Camera.skew: 0.25\nCamera.width: 640\nCamera.height: 480\n"
                                          "Camera.fps: 30\nCamera.imageScale: 0.5\n");
  const Settings s = LoadSettings(old_style, WithFake());
  const auto* fake = dynamic_cast<const FakeSkewCamera*>(s.camera.get());
  ASSERT_NE(fake, nullptr);
  EXPECT_EQ(fake->Skew(), 0.25);
  EXPECT_EQ(fake->width, 320);
  EXPECT_EQ(fake->height, 240);
  EXPECT_EQ(fake->Intrinsics().fx, 250.0);
  EXPECT_EQ(fake->Intrinsics().fy, 200.0);
  EXPECT_EQ(fake->Intrinsics().cx, 159.5);
  EXPECT_EQ(fake->Intrinsics().cy, 119.5);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  EXPECT_NE(DescribeSettings(s).find("camera: FakeSkew 320x240 fx=250 fy=200 cx=159.5 cy=119.5 skew=0.25"),
            std::string::npos)
      << DescribeSettings(s);

  // File.version 1.0: Camera1.skew; the model's own key errors like any other.
  const std::string v1 = WriteTemp("fake_v1.yaml",
                                   "%YAML:1.0\nFile.version: \"1.0\"\nCamera.type: \"FakeSkew\"\n"
                                   "Camera1.fx: 500\nCamera1.fy: 500\nCamera1.cx: 320\nCamera1.cy: 240\n"
                                   "Camera1.skew: -0.5\nCamera.width: 640\nCamera.height: 480\nCamera.fps: 30\n");
  EXPECT_EQ(dynamic_cast<const FakeSkewCamera&>(*LoadSettings(v1, WithFake()).camera).Skew(), -0.5);
  const std::string bad = WriteTemp("fake_bad.yaml",
                                    "%YAML:1.0\nFile.version: \"1.0\"\nCamera.type: \"FakeSkew\"\n"
                                    "Camera1.fx: 500\nCamera1.fy: 500\nCamera1.cx: 320\nCamera1.cy: 240\n"
                                    "Camera.skew: 2\nCamera.width: 640\nCamera.height: 480\nCamera.fps: 30\n");
  EXPECT_EQ(test::ErrorMessage([&] { LoadSettings(bad, WithFake()); }),
            bad + ": key 'Camera1.skew': required key is missing (the file has 'Camera.skew', but "
                  "File.version \"1.0\" files use Camera1.*)");
  // Without the registration the type is unknown.
  EXPECT_NE(test::ErrorMessage([&] { LoadSettings(v1); }).find("value 'FakeSkew' is not one of"), std::string::npos);
}

}  // namespace
}  // namespace fwslam
