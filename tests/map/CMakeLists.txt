fwslam_add_gtest(test_map
  SOURCES test_frame.cc test_map_graph.cc test_map_point.cc
  LIBS fwslam_map
  TIMEOUT 120)

# Run once under -DFWSLAM_SANITIZE=thread: one thread edits poses and
# observations while others read.
fwslam_add_gtest(test_map_concurrency
  SOURCES test_map_concurrency.cc
  LIBS fwslam_map Threads::Threads
  TIMEOUT 120)
