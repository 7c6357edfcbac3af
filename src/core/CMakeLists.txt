fwslam_add_module(core
  SOURCES timer.cc
  PUBLIC_LIBS Eigen3::Eigen)
