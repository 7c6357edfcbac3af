fwslam_add_gtest(test_core
  SOURCES test_timer.cc test_descriptor.cc test_blocking_queue.cc test_one_ahead_stage.cc test_realtime_pacer.cc
  LIBS fwslam_core fwslam_geometry fwslam_io opencv_imgproc opencv_calib3d Threads::Threads)
