# The synthetic rotations the stabilizer tests share; its header exposes cv::Mat
# and geometry's CameraModel, the warping behind it (imgproc) stays private.
add_library(fwslam_preprocess_testing STATIC synthetic_rotation.cc)
target_include_directories(fwslam_preprocess_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fwslam_preprocess_testing PUBLIC fwslam_geometry opencv_core PRIVATE opencv_imgproc)

fwslam_add_gtest(test_preprocess_stabilizer
  SOURCES test_video_stabilizer.cc
  LIBS fwslam_preprocess fwslam_preprocess_testing opencv_imgproc
  LABELS preprocess)

fwslam_add_gtest(test_preprocess_enhance
  SOURCES test_enhance_colour.cc test_enhancer_consistency.cc test_preprocessor.cc test_preprocessing_stage.cc
          test_frame_buffer_pool.cc
  LIBS fwslam_preprocess fwslam_preprocess_testing fwslam_features opencv_imgproc opencv_features2d
       opencv_ximgproc
  LABELS preprocess)

fwslam_add_gtest(test_preprocess_parts
  SOURCES test_stabilizer_parts.cc
  LIBS fwslam_preprocess fwslam_preprocess_testing opencv_imgproc
  LABELS preprocess)

# fw_synth sequences read back, and the residual jitter of a stabilizer run
# against their jitter-free path (shared by the tests and measure_stabilizer).
add_library(fwslam_stabilizer_residual STATIC stabilizer_residual.cc rendered_sequence.cc)
target_include_directories(fwslam_stabilizer_residual PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fwslam_stabilizer_residual PUBLIC fwslam_preprocess fwslam_preprocess_testing
                      PRIVATE opencv_imgcodecs)

# On the fw_synth sequences of tests/sequences.
fwslam_add_gtest(test_preprocess_sequences
  SOURCES test_rendered_sequences.cc
  LIBS fwslam_preprocess fwslam_preprocess_testing fwslam_stabilizer_residual opencv_imgproc opencv_imgcodecs
       opencv_features2d
  LABELS preprocess)
set_tests_properties(test_preprocess_sequences PROPERTIES
  FIXTURES_REQUIRED
    "seq_straight_clean;seq_straight_flap6;seq_straight_flap8;seq_straight_flap10;seq_sharp_flap8;seq_wide_lens_drift")

# fw_stabilize (Examples/Tools/fw_stabilize) end to end.
fwslam_add_gtest(test_fw_stabilize
  SOURCES test_fw_stabilize.cc
  LIBS fwslam_preprocess_testing opencv_imgproc opencv_imgcodecs
  LABELS preprocess)
add_dependencies(test_fw_stabilize fw_stabilize)

# Developer tool, not a test: splits the jitter the stabilizer leaves on a
# fw_synth flight into filter and fit errors (see its header comment).
add_executable(measure_stabilizer measure_stabilizer.cc)
target_link_libraries(measure_stabilizer PRIVATE fwslam_stabilizer_residual)
