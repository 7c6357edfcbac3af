# config: the settings reader, every settings section (a fixture of
# non-default values per section), the camera factory through the loader and
# the one-error reporting of bad files.
fwslam_add_gtest(test_config
  SOURCES test_settings_reader.cc test_settings.cc test_slam_settings.cc test_camera_factory.cc
          test_preprocess_settings.cc
  LIBS fwslam_config opencv_imgproc
  TIMEOUT 120)

