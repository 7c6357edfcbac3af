fwslam_add_gtest(test_core
  SOURCES test_timer.cc test_blocking_queue.cc test_one_ahead_stage.cc test_realtime_pacer.cc
  LIBS fwslam_core Threads::Threads)
