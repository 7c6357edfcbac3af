# io sits above the algorithm modules: it parses settings into their config
# structs and reads/writes sequences and trajectories.
fwslam_add_module(io
  SOURCES settings_reader.cc
  PUBLIC_LIBS fwslam_core fwslam_geometry opencv_core)
