fwslam_add_gtest(test_place_recognition
  SOURCES test_orb_vocabulary.cc test_key_frame_database.cc test_bow_matcher.cc test_place_benchmark.cc
  LIBS fwslam_place_recognition
  TIMEOUT 120)
