# core: the types, errors, timers, queues and thread helpers every module uses.
# Its headers expose Eigen (core/types.h) and std::thread (core/one_ahead_stage.h).
fwslam_add_module(core
  SOURCES
    heap.cc
    thread_name.cc
    thread_priority.cc
    timer.cc
  PUBLIC_LIBS Eigen3::Eigen Threads::Threads)
