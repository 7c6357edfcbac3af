# io: the file formats (image sequences, the prefetcher, TUM trajectories, the
# GPS CSV, the JSON and PLY writers).
fwslam_add_gtest(test_io
  SOURCES test_image_sequence.cc test_sequence_prefetcher.cc test_trajectory_io.cc
  LIBS fwslam_io opencv_imgproc opencv_imgcodecs opencv_videoio
  TIMEOUT 120)

fwslam_add_gtest(test_io_gps_csv
  SOURCES test_gps_csv.cc
  LIBS fwslam_io GeographicLib::GeographicLib
  LABELS evaluation
  TIMEOUT 60)

fwslam_add_gtest(test_io_writers SOURCES test_writers.cc LIBS fwslam_io TIMEOUT 60)

# A rendered sequence read the way mono_fw does.
fwslam_add_gtest(test_io_rendered_sequence
  SOURCES test_rendered_sequence.cc
  LIBS fwslam_config fwslam_io
  TIMEOUT 60)
set_tests_properties(test_io_rendered_sequence PROPERTIES FIXTURES_REQUIRED seq_straight_clean)
