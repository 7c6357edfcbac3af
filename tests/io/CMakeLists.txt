fwslam_add_gtest(test_io
  SOURCES test_settings.cc test_kannala_brandt_camera.cc test_image_sequence.cc
  LIBS fwslam_core fwslam_geometry fwslam_io opencv_imgproc opencv_imgcodecs opencv_videoio
       opencv_calib3d
  TIMEOUT 120)
