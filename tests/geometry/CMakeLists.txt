fwslam_add_gtest(test_geometry
  SOURCES test_two_view_reconstruction.cc test_sim3.cc test_epipolar_segment.cc
  LIBS fwslam_geometry
  TIMEOUT 120)
