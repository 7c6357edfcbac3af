fwslam_add_gtest(test_optimization
  SOURCES test_reprojection_error.cc test_pose_optimization.cc test_bundle_adjustment.cc
          test_loop_optimization.cc
  LIBS fwslam_optimization
  TIMEOUT 120)
