fwslam_add_gtest(test_map
  SOURCES
    test_erased_keyframes.cc
    test_frame.cc
    test_id_source.cc
    test_map_builder.cc
    test_map_graph.cc
    test_map_point.cc
  LIBS fwslam_map Threads::Threads
  TIMEOUT 120)

# Run once under -DFWSLAM_SANITIZE=thread: one thread edits poses and
# observations while others read.
fwslam_add_gtest(test_map_concurrency
  SOURCES test_map_concurrency.cc
  LIBS fwslam_map Threads::Threads
  TIMEOUT 120)

# A map built by a deterministic System over the first frames of a rendered
# flight, rebuilt from its snapshot, must equal it field by field.
fwslam_add_gtest(test_map_from_tracking
  SOURCES test_map_from_tracking.cc
  LIBS fwslam_map fwslam_slam fwslam_config fwslam_io
  LABELS e2e
  TIMEOUT 600)
set_tests_properties(test_map_from_tracking PROPERTIES FIXTURES_REQUIRED seq_straight_clean)
