fwslam_add_gtest(test_matching
  SOURCES test_orb_matcher.cc test_matcher_timing.cc test_triangulation_search.cc
  LIBS fwslam_matching fwslam_features fwslam_geometry
  TIMEOUT 120)
