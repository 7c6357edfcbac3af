fwslam_add_gtest(test_geometry
  SOURCES test_two_view_reconstruction.cc test_sim3.cc test_epipolar_segment.cc test_camera_model.cc
          test_kannala_brandt_camera.cc
  LIBS fwslam_geometry opencv_imgproc opencv_calib3d
  TIMEOUT 120)
