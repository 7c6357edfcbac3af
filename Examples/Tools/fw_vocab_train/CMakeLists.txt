fwslam_add_tool(fw_vocab_train
  SOURCES fw_vocab_train.cc
  LIBS bow opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d)

# Place-recognition quality of vocabularies on a rendered sequence (figures in Vocabulary/README.md).
fwslam_add_tool(fw_vocab_eval
  SOURCES fw_vocab_eval.cc
  LIBS bow opencv_core opencv_imgcodecs opencv_features2d)

# End-to-end test of the tool. CTest registration is in Thirdparty/bow (a
# directory with testing enabled): the top-level enable_testing() comes after
# add_subdirectory(Examples), so an add_test here would be dropped.
if(FWSLAM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_executable(test_fw_vocab_train
    test_fw_vocab_train.cc ${PROJECT_SOURCE_DIR}/Thirdparty/bow/tests/synthetic_descriptors.cc)
  target_link_libraries(test_fw_vocab_train PRIVATE bow opencv_core opencv_imgproc opencv_imgcodecs
                        opencv_features2d GTest::gtest GTest::gtest_main)
  target_include_directories(test_fw_vocab_train PRIVATE ${PROJECT_SOURCE_DIR}/Thirdparty/bow/tests)
  target_compile_definitions(test_fw_vocab_train PRIVATE
      FWSLAM_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
      FWSLAM_TEST_DATA_DIR="${CMAKE_BINARY_DIR}/test_data")
  add_dependencies(test_fw_vocab_train fw_vocab_train)
endif()
