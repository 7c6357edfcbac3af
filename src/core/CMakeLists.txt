fwslam_add_module(core
  SOURCES heap.cc thread_name.cc thread_priority.cc timer.cc
  PUBLIC_LIBS Eigen3::Eigen)
