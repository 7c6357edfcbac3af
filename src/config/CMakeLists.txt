# config: turns a settings file (ORB-SLAM3 YAML) into the option structs of
# every module below it, checked once, all problems in one error.
fwslam_add_module(config
  SOURCES camera_settings.cc preprocess_settings.cc settings.cc settings_reader.cc slam_settings.cc
          system_settings.cc
  PUBLIC_LIBS fwslam_core fwslam_geometry fwslam_features fwslam_preprocess fwslam_matching fwslam_slam
              opencv_core
  PRIVATE_LIBS opencv_imgproc)
