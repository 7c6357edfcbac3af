fwslam_add_gtest(test_place_recognition
  SOURCES test_orb_vocabulary.cc test_key_frame_database.cc test_bow_matcher.cc test_place_benchmark.cc
          test_real_orb.cc
  LIBS fwslam_place_recognition fwslam_features opencv_imgproc
  TIMEOUT 120)

# Run once under -DFWSLAM_SANITIZE=thread: LocalMapping-like adds/erases while
# Tracking- and LoopClosing-like threads query.
fwslam_add_gtest(test_place_recognition_concurrency
  SOURCES test_key_frame_database_concurrency.cc
  LIBS fwslam_place_recognition Threads::Threads
  TIMEOUT 120)
