add_library(fwslam_preprocess_testing STATIC synthetic_rotation.cc)
target_include_directories(fwslam_preprocess_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fwslam_preprocess_testing PUBLIC fwslam_geometry opencv_imgproc)

fwslam_add_gtest(test_preprocess_stabilizer
  SOURCES test_video_stabilizer.cc
  LIBS fwslam_preprocess fwslam_preprocess_testing
  LABELS preprocess)

fwslam_add_gtest(test_preprocess_enhance
  SOURCES test_enhance_colour.cc test_preprocessor.cc test_preprocessing_stage.cc test_frame_buffer_pool.cc
  LIBS fwslam_preprocess fwslam_preprocess_testing opencv_features2d opencv_ximgproc
  LABELS preprocess)

fwslam_add_gtest(test_preprocess_parts
  SOURCES test_stabilizer_parts.cc
  LIBS fwslam_preprocess fwslam_preprocess_testing
  LABELS preprocess)

# On the fw_synth sequences of tests/sequences (only when fw_synth exists).
if(TARGET fw_synth)
  fwslam_add_gtest(test_preprocess_sequences
    SOURCES test_rendered_sequences.cc rendered_sequence.cc
    LIBS fwslam_preprocess fwslam_preprocess_testing opencv_imgcodecs opencv_features2d
    LABELS preprocess)
  set_tests_properties(test_preprocess_sequences PROPERTIES
    FIXTURES_REQUIRED "seq_straight_clean;seq_straight_flap6;seq_straight_flap8;seq_straight_flap10;seq_sharp_flap8")
endif()

if(TARGET fw_stabilize)
  fwslam_add_gtest(test_fw_stabilize
    SOURCES test_fw_stabilize.cc
    LIBS fwslam_preprocess_testing opencv_imgcodecs
    LABELS preprocess)
  add_dependencies(test_fw_stabilize fw_stabilize)
endif()
