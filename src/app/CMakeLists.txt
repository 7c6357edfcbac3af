# app: what the executables share: run reporting (stats.json, the end-of-run summary).
fwslam_add_module(app
  SOURCES run_stats.cc
  PUBLIC_LIBS fwslam_core fwslam_slam
  PRIVATE_LIBS fwslam_io)
