fwslam_add_module(geometry
  SOURCES camera_model.cc
  PUBLIC_LIBS fwslam_core opencv_core)
