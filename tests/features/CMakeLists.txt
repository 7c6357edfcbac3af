fwslam_add_gtest(test_features
  SOURCES test_orb_extractor.cc test_feature_matching.cc test_descriptor.cc
  LIBS fwslam_features fwslam_geometry opencv_imgproc opencv_features2d
  TIMEOUT 120)
