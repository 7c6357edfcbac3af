fwslam_add_gtest(test_io
  SOURCES test_settings.cc test_kannala_brandt_camera.cc test_image_sequence.cc test_sequence_prefetcher.cc
  LIBS fwslam_core fwslam_geometry fwslam_io opencv_imgproc opencv_imgcodecs opencv_videoio
       opencv_calib3d
  TIMEOUT 120)

# With fw_synth present: read a rendered sequence the way mono_fw does.
if(TARGET fw_synth)
  fwslam_add_gtest(test_io_rendered_sequence
    SOURCES test_rendered_sequence.cc
    LIBS fwslam_core fwslam_geometry fwslam_io
    TIMEOUT 60)
  set_tests_properties(test_io_rendered_sequence PROPERTIES FIXTURES_REQUIRED seq_straight_clean)
endif()
