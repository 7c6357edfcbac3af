# fw_vocab_train end to end (the bow library's own tests live in Thirdparty/bow/tests).
fwslam_add_gtest(test_fw_vocab_train
  SOURCES test_fw_vocab_train.cc ${PROJECT_SOURCE_DIR}/Thirdparty/bow/tests/synthetic_descriptors.cc
  LIBS bow opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d
  LABELS bow
  TIMEOUT 120)
target_include_directories(test_fw_vocab_train PRIVATE ${PROJECT_SOURCE_DIR}/Thirdparty/bow/tests)
add_dependencies(test_fw_vocab_train fw_vocab_train)
