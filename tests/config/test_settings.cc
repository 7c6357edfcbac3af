#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "fwslam/core/error.h"
#include "fwslam/geometry/kannala_brandt_camera.h"
#include "fwslam/config/settings.h"

#include "../testing/error_message.h"

namespace fwslam {
namespace {

const std::string kData = std::string(FWSLAM_SOURCE_DIR) + "/tests/config/data/";
const std::string kOrbSlam3 = kData + "orbslam3/";

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(FWSLAM_TEST_DATA_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// A minimal valid old-style camera, to which tests add keys.
const std::string kMinimalCamera =
    "%YAML:1.0\n"
    "Camera.fx: 500\nCamera.fy: 500\nCamera.cx: 320\nCamera.cy: 240\n"
    "Camera.width: 640\nCamera.height: 480\nCamera.fps: 30\n";

std::string LoadError(const std::string& path) {
  return test::ErrorMessage([&] { LoadSettings(path); });
}

const PinholeRadTanCamera& RadTan(const Settings& settings) {
  const auto* camera = dynamic_cast<const PinholeRadTanCamera*>(settings.camera.get());
  if (!camera) throw Error("not a PinholeRadTanCamera");
  return *camera;
}

const KannalaBrandt8Camera& Fisheye(const Settings& settings) {
  const auto* camera = dynamic_cast<const KannalaBrandt8Camera*>(settings.camera.get());
  if (!camera) throw Error("not a KannalaBrandt8Camera");
  return *camera;
}

// Input frame size, working size (after Camera.imageScale or newWidth) and the
// camera model's size, which is the working size.
void ExpectSizes(const Settings& s, int input_width, int input_height, int width, int height) {
  EXPECT_EQ(s.input_width, input_width);
  EXPECT_EQ(s.input_height, input_height);
  EXPECT_EQ(s.width, width);
  EXPECT_EQ(s.height, height);
  EXPECT_EQ(s.camera->width, width);
  EXPECT_EQ(s.camera->height, height);
}

// To the last bit: values read from the file, or resized by factors exact in binary.
void ExpectIntrinsics(const CameraModel& camera, double fx, double fy, double cx, double cy) {
  EXPECT_EQ(camera.Intrinsics().fx, fx);
  EXPECT_EQ(camera.Intrinsics().fy, fy);
  EXPECT_EQ(camera.Intrinsics().cx, cx);
  EXPECT_EQ(camera.Intrinsics().cy, cy);
}

void ExpectDistortion(const PinholeRadTanCamera& camera, const PinholeRadTanCamera::Distortion& d) {
  EXPECT_EQ(camera.Coefficients().k1, d.k1);
  EXPECT_EQ(camera.Coefficients().k2, d.k2);
  EXPECT_EQ(camera.Coefficients().p1, d.p1);
  EXPECT_EQ(camera.Coefficients().p2, d.p2);
  EXPECT_EQ(camera.Coefficients().k3, d.k3);
}

void ExpectDistortion(const KannalaBrandt8Camera& camera, const KannalaBrandt8Camera::Distortion& d) {
  EXPECT_EQ(camera.Coefficients().k1, d.k1);
  EXPECT_EQ(camera.Coefficients().k2, d.k2);
  EXPECT_EQ(camera.Coefficients().k3, d.k3);
  EXPECT_EQ(camera.Coefficients().k4, d.k4);
}

void ExpectDefaultOrbAndSystem(const Settings& s) {
  EXPECT_EQ(s.orb.num_features, ORBextractorConfig().num_features);
  EXPECT_EQ(s.orb.scale_factor, ORBextractorConfig().scale_factor);
  EXPECT_EQ(s.orb.num_levels, ORBextractorConfig().num_levels);
  EXPECT_EQ(s.orb.initial_fast_threshold, ORBextractorConfig().initial_fast_threshold);
  EXPECT_EQ(s.orb.min_fast_threshold, ORBextractorConfig().min_fast_threshold);
  EXPECT_EQ(s.system.deterministic, SystemConfig().deterministic);
  EXPECT_EQ(s.system.seed, SystemConfig().seed);
  EXPECT_EQ(s.system.use_stabilizer_rotation_prior, SystemConfig().use_stabilizer_rotation_prior);
}

TEST(Settings, CameraSectionOldStyleEveryField) {
  const Settings s = LoadSettings(kData + "camera_old_style.yaml");
  EXPECT_EQ(s.path, kData + "camera_old_style.yaml");
  EXPECT_FALSE(s.version_1_0);
  const auto& camera = RadTan(s);
  EXPECT_EQ(camera.Name(), "PinHole");
  // Camera.imageScale 0.5: 1280x720 -> 640x360, pixel centres kept aligned.
  ExpectSizes(s, 1280, 720, 640, 360);
  EXPECT_TRUE(s.NeedsResize());
  ExpectIntrinsics(camera, 405.75, 404.625, 327.625, 175.5);
  ExpectDistortion(camera, {-0.081, 0.0125, 0.0007, -0.0004, -0.0021});
  EXPECT_EQ(s.fps, 24.5);
  EXPECT_TRUE(s.rgb);
  EXPECT_TRUE(s.warnings.empty());
  ExpectDefaultOrbAndSystem(s);
}

TEST(Settings, CameraSectionFisheyeResizedEveryField) {
  const Settings s = LoadSettings(kData + "camera_fisheye_resized.yaml");
  EXPECT_TRUE(s.version_1_0);
  const auto& camera = Fisheye(s);
  EXPECT_EQ(camera.Name(), "KannalaBrandt8");
  ExpectSizes(s, 1024, 768, 640, 480);
  ExpectIntrinsics(camera, 237.8125, 237.34375, 319.34375, 240.125);
  ExpectDistortion(camera, {0.021, -0.0042, 0.0013, -0.00021});
  EXPECT_EQ(s.fps, 15);
  EXPECT_FALSE(s.rgb);
  EXPECT_TRUE(s.warnings.empty());
  ExpectDefaultOrbAndSystem(s);
}

TEST(Settings, OrbExtractorSectionEveryField) {
  const Settings s = LoadSettings(kData + "orb_extractor.yaml");
  EXPECT_EQ(s.orb.num_features, 2345);
  EXPECT_EQ(s.orb.scale_factor, 1.35);
  EXPECT_EQ(s.orb.num_levels, 6);
  EXPECT_EQ(s.orb.initial_fast_threshold, 17);
  EXPECT_EQ(s.orb.min_fast_threshold, 5);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(Settings, SystemSectionEveryField) {
  const Settings s = LoadSettings(kData + "system.yaml");
  EXPECT_TRUE(s.system.deterministic);
  EXPECT_EQ(s.system.seed, 4242);
  EXPECT_FALSE(s.system.use_stabilizer_rotation_prior);
  EXPECT_FALSE(s.system.pipeline_preprocessing);
  EXPECT_FALSE(s.system.pipeline_extraction);
  EXPECT_TRUE(s.system.live_camera);
  EXPECT_EQ(s.system.background_thread_nice, 7);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_NE(DescribeSettings(s).find("liveCamera=1 backgroundThreadNice=7"), std::string::npos)
      << DescribeSettings(s);
  EXPECT_FALSE(LoadSettings(WriteTemp("offline.yaml", kMinimalCamera)).system.live_camera);  // Default.
}

TEST(Settings, LoopClosingSectionEveryField) {
  const Settings s = LoadSettings(kData + "loop_closing.yaml");
  const LoopClosingOptions& l = s.loop_closing;
  EXPECT_FALSE(l.enable);
  EXPECT_EQ(l.min_map_keyframes, 12);
  EXPECT_EQ(l.min_keyframes_since_loop, 7);
  EXPECT_EQ(l.consistent_keyframes, 4);
  EXPECT_EQ(l.verify_covisibles, 3);
  EXPECT_EQ(l.bow_nn_ratio, 0.8);
  EXPECT_EQ(l.min_bow_matches, 25);
  EXPECT_EQ(l.ransac_iterations, 200);
  EXPECT_EQ(l.chi2_threshold, 7.5);
  EXPECT_EQ(l.min_pnp_inliers, 12);
  EXPECT_EQ(l.min_scale_pairs, 18);
  EXPECT_EQ(l.search_radius_factor, 8.0);
  EXPECT_EQ(l.min_total_matches, 45);
  EXPECT_EQ(l.covisible_checks, 4);
  EXPECT_EQ(l.covisible_min_matches, 25);
  EXPECT_EQ(l.window_max_rotation_deg, 3.0);
  EXPECT_EQ(l.window_max_shift_ratio, 0.08);
  EXPECT_EQ(l.prior_drift_ratio, 0.03);
  EXPECT_EQ(l.hypothesis_max_failures, 3);
  EXPECT_EQ(l.min_member_inliers, 11);
  EXPECT_EQ(l.nearby_distance_ratio, 0.7);
  EXPECT_EQ(l.nearby_max_angle_deg, 40.0);
  EXPECT_EQ(l.max_drift_ratio, 0.15);
  EXPECT_EQ(l.fuse_radius_factor, 3.0);
  EXPECT_EQ(l.essential_min_weight, 90);
  EXPECT_EQ(l.pose_graph_iterations, 15);
  EXPECT_FALSE(l.global_ba);
  EXPECT_EQ(l.global_ba_iterations, 7);
  EXPECT_EQ(l.queue_capacity, 5u);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(Settings, LoopClosingBadValuesNameTheirKeys) {
  const std::string path = WriteTemp("bad_loop.yaml", kMinimalCamera +
                                                          "LoopClosing.bowNNRatio: 0\n"
                                                          "LoopClosing.minBowMatches: 10\n"
                                                          "LoopClosing.minPnPInliers: 15\n"
                                                          "LoopClosing.maxDriftRatio: 0\n"
                                                          "LoopClosing.minMapKeyFrames: 1\n");
  try {
    LoadSettings(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("key 'LoopClosing.bowNNRatio'"), std::string::npos) << what;
    EXPECT_NE(what.find("key 'LoopClosing.minPnPInliers'"), std::string::npos) << what;
    EXPECT_NE(what.find("key 'LoopClosing.maxDriftRatio'"), std::string::npos) << what;
    EXPECT_NE(what.find("key 'LoopClosing.minMapKeyFrames'"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(Settings, OrbSlam3EuRoCLoadsUnchanged) {
  const Settings s = LoadSettings(kOrbSlam3 + "EuRoC.yaml");
  EXPECT_TRUE(s.version_1_0);
  const auto& camera = RadTan(s);
  EXPECT_EQ(camera.Name(), "PinHole");
  ExpectSizes(s, 752, 480, 600, 350);
  const double sx = 600.0 / 752.0, sy = 350.0 / 480.0;
  EXPECT_DOUBLE_EQ(camera.Intrinsics().fx, 458.654 * sx);
  EXPECT_DOUBLE_EQ(camera.Intrinsics().fy, 457.296 * sy);
  EXPECT_DOUBLE_EQ(camera.Intrinsics().cx, (367.215 + 0.5) * sx - 0.5);
  EXPECT_DOUBLE_EQ(camera.Intrinsics().cy, (248.375 + 0.5) * sy - 0.5);
  ExpectDistortion(camera, {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0});
  EXPECT_EQ(s.fps, 20);
  EXPECT_TRUE(s.rgb);
  ExpectDefaultOrbAndSystem(s);  // EuRoC's ORBextractor values are ORB-SLAM3's defaults.
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

TEST(Settings, OrbSlam3TUM1LoadsUnchanged) {
  const Settings s = LoadSettings(kOrbSlam3 + "TUM1.yaml");
  EXPECT_TRUE(s.version_1_0);
  const auto& camera = RadTan(s);
  ExpectSizes(s, 640, 480, 640, 480);
  EXPECT_FALSE(s.NeedsResize());
  ExpectIntrinsics(camera, 517.306408, 516.469215, 318.643040, 255.313989);
  ExpectDistortion(camera, {0.262383, -0.953104, -0.005358, 0.002628, 1.163314});
  EXPECT_EQ(s.fps, 30);
  EXPECT_TRUE(s.rgb);
  ExpectDefaultOrbAndSystem(s);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

TEST(Settings, OrbSlam3TUMVIFisheyeLoadsUnchanged) {
  const Settings s = LoadSettings(kOrbSlam3 + "TUM-VI.yaml");
  EXPECT_TRUE(s.version_1_0);
  const auto& camera = Fisheye(s);
  ExpectSizes(s, 512, 512, 512, 512);
  ExpectIntrinsics(camera, 190.978477, 190.973307, 254.931706, 256.897442);
  ExpectDistortion(camera, {0.003482389402, 0.000715034845, -0.002053236141, 0.000202936736});
  EXPECT_EQ(s.fps, 20);
  EXPECT_TRUE(s.rgb);
  EXPECT_EQ(s.orb.num_features, 1500);
  EXPECT_EQ(s.orb.scale_factor, 1.2);
  EXPECT_EQ(s.orb.num_levels, 8);
  EXPECT_EQ(s.orb.initial_fast_threshold, 20);
  EXPECT_EQ(s.orb.min_fast_threshold, 7);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

TEST(Settings, MinimalFileTakesDocumentedDefaults) {
  const std::string path = WriteTemp("minimal.yaml",
                                     "%YAML:1.0\n"
                                     "Camera.fx: 500\nCamera.fy: 501\nCamera.cx: 320\nCamera.cy: 240\n"
                                     "Camera.width: 640\nCamera.height: 480\n");
  const Settings s = LoadSettings(path);
  const auto& camera = RadTan(s);
  EXPECT_TRUE(camera.Coefficients().IsZero());
  EXPECT_EQ(s.fps, 30);
  EXPECT_FALSE(s.rgb);
  ExpectDefaultOrbAndSystem(s);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0], path + ": key 'Camera.fps' is missing, assuming 30 fps");
}

TEST(Settings, UnknownKeysWarnKnownOrbSlam3KeysAreQuiet) {
  const std::string path = WriteTemp("unknown.yaml", kMinimalCamera +
                                                         "Camera.fxx: 3\n"
                                                         "System.determinstic: 1\n"
                                                         "Viewer.PointSize: 2.0\n"
                                                         "System.SaveAtlasToFile: \"atlas\"\n"
                                                         "IMU.NoiseGyro: 1.7e-4\n"
                                                         "Camera.bf: 40.0\n");
  const Settings s = LoadSettings(path);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_EQ(s.warnings[0], path + ": unknown key 'Camera.fxx' is ignored");
  EXPECT_EQ(s.warnings[1], path + ": unknown key 'System.determinstic' is ignored");
}

TEST(Settings, ReferenceFileListsEveryQuietlyIgnoredKey) {
  std::ifstream in(std::string(FWSLAM_SOURCE_DIR) + "/config/reference.yaml");
  const std::set<std::string> words{std::istream_iterator<std::string>(in),
                                    std::istream_iterator<std::string>()};
  for (const std::string& key : KnownUnusedKeys()) {
    const std::string shown = key.back() == '.' ? key + "*" : key;
    EXPECT_EQ(words.count(shown), 1u) << shown;
  }
}

TEST(Settings, EveryProblemReportedInOneError) {
  const std::string path = WriteTemp("bad.yaml",
                                     "%YAML:1.0\n"
                                     "Camera.type: \"Rectified\"\n"
                                     "Camera.fx: -5\n"
                                     "Camera.fy: \"five hundred\"\n"
                                     "Camera.cx: 700\n"
                                     "Camera.k1: 0.1\n"
                                     "Camera.width: 640\n"
                                     "Camera.fps: 0\n"
                                     "Camera.RGB: 2\n"
                                     "ORBextractor.nFeatures: 0\n"
                                     "ORBextractor.scaleFactor: 1\n"
                                     "ORBextractor.nLevels: 2.5\n"
                                     "ORBextractor.iniThFAST: 10\n"
                                     "ORBextractor.minThFAST: 12\n"
                                     "System.seed: -1\n"
                                     "System.deterministic: \"yes\"\n"
                                     "System.backgroundThreadNice: 20\n");
  EXPECT_EQ(LoadError(path),
            path +
                ": key 'Camera.type': value 'Rectified' is not one of: KannalaBrandt8, PinHole; "
                "key 'Camera.fx': value -5 must be in [1, 1e+06]; "
                "key 'Camera.fy': expected a number; "
                "key 'Camera.cy': required key is missing; "
                "key 'Camera.k2': missing while other distortion coefficients are given (Camera.k1); "
                "key 'Camera.p1': missing while other distortion coefficients are given (Camera.k1); "
                "key 'Camera.p2': missing while other distortion coefficients are given (Camera.k1); "
                "key 'Camera.height': required key is missing; "
                "key 'Camera.cx': value 700 must lie on the image, in [0, 640]; "
                "key 'Camera.fps': value 0 must be in [0.1, 10000]; "
                "key 'Camera.RGB': expected a boolean (0/1 or true/false); "
                "key 'ORBextractor.nFeatures': value 0 must be in [1, 1e+06]; "
                "key 'ORBextractor.scaleFactor': value 1 must be > 1; "
                "key 'ORBextractor.nLevels': expected an integer; "
                "key 'ORBextractor.minThFAST': value 12 must be <= ORBextractor.iniThFAST (10); "
                "key 'System.deterministic': expected a boolean (0/1 or true/false); "
                "key 'System.seed': value -1 must be in [0, 2.14748e+09]; "
                "key 'System.backgroundThreadNice': value 20 must be in [0, 19]");
}

TEST(Settings, WrongKeyStyleGetsAHint) {
  const std::string v1 = WriteTemp("v1_with_old_keys.yaml",
                                   "%YAML:1.0\nFile.version: \"1.0\"\nCamera.type: \"PinHole\"\n"
                                   "Camera.fx: 500\nCamera1.fy: 500\nCamera1.cx: 320\nCamera1.cy: 240\n"
                                   "Camera.width: 640\nCamera.height: 480\nCamera.fps: 30\n");
  EXPECT_EQ(LoadError(v1), v1 + ": key 'Camera1.fx': required key is missing (the file has "
                                "'Camera.fx', but File.version \"1.0\" files use Camera1.*)");
  const std::string v1_distortion =
      WriteTemp("v1_with_old_distortion.yaml",
                "%YAML:1.0\nFile.version: \"1.0\"\nCamera.type: \"PinHole\"\n"
                "Camera1.fx: 500\nCamera1.fy: 500\nCamera1.cx: 320\nCamera1.cy: 240\n"
                "Camera.k1: 0.1\nCamera.k2: 0.01\nCamera.p1: 0.0\nCamera.p2: 0.0\nCamera.k3: 0.001\n"
                "Camera.width: 640\nCamera.height: 480\nCamera.fps: 30\n");
  std::string expected = v1_distortion + ": ";
  for (const std::string name : {"k1", "k2", "p1", "p2", "k3"}) {
    expected += std::string(name == "k1" ? "" : "; ") + "key 'Camera1." + name +
                "': missing (the file has 'Camera." + name +
                "', but File.version \"1.0\" files use Camera1.*)";
  }
  EXPECT_EQ(LoadError(v1_distortion), expected);
  const std::string old = WriteTemp("old_with_v1_keys.yaml",
                                    "%YAML:1.0\nCamera1.fx: 500\nCamera.fy: 500\nCamera.cx: 320\n"
                                    "Camera.cy: 240\nCamera.width: 640\nCamera.height: 480\n");
  EXPECT_EQ(LoadError(old), old + ": key 'Camera.fx': required key is missing (the file has "
                                  "'Camera1.fx', which needs File.version: \"1.0\")");
}

TEST(Settings, VersionAndResizeErrors) {
  const std::string version = WriteTemp("version.yaml", kMinimalCamera + "File.version: \"2.0\"\n");
  EXPECT_EQ(LoadError(version), version + ": key 'File.version': value '2.0' is not one of: 1.0");
  // Unquoted, YAML reads a number; ORB-SLAM3 would silently take the old style.
  const std::string unquoted = WriteTemp("version_unquoted.yaml", kMinimalCamera + "File.version: 1.0\n");
  EXPECT_EQ(LoadError(unquoted), unquoted + ": key 'File.version': expected a string");
  const std::string v1_no_type =
      WriteTemp("v1_no_type.yaml",
                "%YAML:1.0\nFile.version: \"1.0\"\nCamera1.fx: 500\nCamera1.fy: 500\nCamera1.cx: 320\n"
                "Camera1.cy: 240\nCamera.width: 640\nCamera.height: 480\nCamera.fps: 30\n");
  EXPECT_EQ(LoadError(v1_no_type), v1_no_type + ": key 'Camera.type': required key is missing");
  const std::string both =
      WriteTemp("resize_both.yaml", kMinimalCamera + "Camera.imageScale: 0.5\nCamera.newWidth: 320\n");
  EXPECT_EQ(LoadError(both),
            both + ": key 'Camera.imageScale': cannot be combined with Camera.newWidth/newHeight");
  const std::string new_width = WriteTemp("new_width.yaml", kMinimalCamera + "Camera.newWidth: 0\n");
  EXPECT_EQ(LoadError(new_width), new_width + ": key 'Camera.newWidth': value 0 must be in [1, 100000]");
  const std::string fisheye = WriteTemp("fisheye_partial.yaml",
                                        kMinimalCamera + "Camera.type: \"KannalaBrandt8\"\n"
                                                         "Camera.k1: 0.1\nCamera.k2: 0.01\n"
                                                         "Camera.k3: 0.001\n");
  EXPECT_EQ(LoadError(fisheye), fisheye + ": key 'Camera.k4': missing while other distortion "
                                          "coefficients are given (Camera.k1, Camera.k2, Camera.k3)");
}

TEST(Settings, NewWidthAloneKeepsTheOtherSide) {
  const std::string path = WriteTemp("new_width_only.yaml", kMinimalCamera + "Camera.newWidth: 320\n");
  const Settings s = LoadSettings(path);
  ExpectSizes(s, 640, 480, 320, 480);
  ExpectIntrinsics(*s.camera, 250.0, 500.0, 159.75, 240.0);
}

TEST(Settings, CheckCatchesHandBuiltInconsistencies) {
  Settings s = LoadSettings(kData + "orb_extractor.yaml");
  EXPECT_NO_THROW(s.Check());
  auto expect_error = [](const Settings& bad, const std::string& message) {
    try {
      bad.Check();
      ADD_FAILURE() << "expected: " << message;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  Settings resized = s;
  resized.width = 320;
  expect_error(resized, s.path + ": camera model is 640x480 but the working size is 320x480");
  Settings bad_orb = s;
  bad_orb.orb.num_levels = 0;
  expect_error(bad_orb, s.path + ": ORBextractor.nLevels must be in [1, 16]");
  Settings no_camera;
  expect_error(no_camera, "settings: no camera model");
  Settings bad_fps = s;
  bad_fps.fps = 0;
  expect_error(bad_fps, s.path + ": Camera.fps must be positive");
}

TEST(Settings, MissingFileNamesIt) {
  EXPECT_EQ(LoadError("/nonexistent/mono.yaml"), "/nonexistent/mono.yaml: cannot open settings file");
}

TEST(Settings, ToWorkingSizeResizesAndChecksTheFrameSize) {
  const Settings s = LoadSettings(kData + "camera_old_style.yaml");
  cv::Mat frame(720, 1280, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat working = s.ToWorkingSize(frame);
  EXPECT_EQ(working.cols, 640);
  EXPECT_EQ(working.rows, 360);
  EXPECT_EQ(working.at<cv::Vec3b>(100, 100), cv::Vec3b(10, 20, 30));
  try {
    s.ToWorkingSize(cv::Mat(480, 640, CV_8UC1));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              kData + "camera_old_style.yaml: frame is 640x480 but Camera.width x Camera.height is 1280x720");
  }
}

TEST(Settings, DescribeListsEffectiveValues) {
  const Settings s = LoadSettings(kData + "camera_fisheye_resized.yaml");
  const std::string text = DescribeSettings(s);
  EXPECT_NE(text.find("camera: KannalaBrandt8 640x480 fx=237.812 fy=237.344 cx=319.344 cy=240.125 "
                      "k1=0.021 k2=-0.0042 k3=0.0013 k4=-0.00021"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("resize: 1024x768 -> 640x480"), std::string::npos) << text;
}

TEST(Settings, ConfigFilesLoadWithoutWarnings) {
  const std::string config = std::string(FWSLAM_SOURCE_DIR) + "/config/";
  const Settings synth = LoadSettings(config + "fw_synth_640x360.yaml");
  EXPECT_EQ(synth.width, 640);
  EXPECT_EQ(synth.height, 360);
  EXPECT_EQ(synth.camera->Intrinsics().fx, 512.0);
  EXPECT_EQ(synth.camera->Intrinsics().cx, 319.5);
  ExpectDistortion(RadTan(synth), {-0.08, 0.012, 0.0004, -0.0003, 0.0});
  EXPECT_EQ(synth.fps, 30);
  EXPECT_TRUE(synth.warnings.empty()) << synth.warnings.front();

  const Settings paper = LoadSettings(config + "fw_1920x1080.yaml");
  EXPECT_TRUE(paper.version_1_0);
  EXPECT_EQ(paper.width, 1920);
  EXPECT_EQ(paper.height, 1080);
  EXPECT_FALSE(paper.NeedsResize());
  EXPECT_EQ(paper.camera->Intrinsics().fx, 1536.0);
  EXPECT_EQ(paper.camera->Intrinsics().cy, 539.5);
  EXPECT_EQ(paper.orb.num_features, 2000);
  EXPECT_TRUE(paper.warnings.empty()) << paper.warnings.front();

  const Settings reference = LoadSettings(config + "reference.yaml");
  EXPECT_EQ(reference.width, 640);
  EXPECT_EQ(reference.height, 480);
  EXPECT_TRUE(RadTan(reference).Coefficients().IsZero());
  ExpectDefaultOrbAndSystem(reference);  // The reference file shows the defaults.
  EXPECT_FALSE(reference.rgb);
  EXPECT_EQ(reference.fps, 30);
  EXPECT_TRUE(reference.warnings.empty()) << reference.warnings.front();
}

}  // namespace
}  // namespace fwslam
