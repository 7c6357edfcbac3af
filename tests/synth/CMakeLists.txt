fwslam_add_gtest(test_synth
  SOURCES test_synth_options.cc test_synth_trajectory.cc test_synth_render.cc test_render_sequence.cc
  LIBS fwslam_synth fwslam_io opencv_imgcodecs opencv_imgproc opencv_core GeographicLib::GeographicLib
  TIMEOUT 300)
add_dependencies(test_synth fw_synth)  # One case runs the executable.
