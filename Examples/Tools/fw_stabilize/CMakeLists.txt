# fw_stabilize: the front-end alone on a sequence (the settings loader and
# sequence reader of the io module, the stabilizer and enhancer of preprocess).
fwslam_add_tool(fw_stabilize
  SOURCES fw_stabilize.cc stabilization_report.cc
  LIBS fwslam_io fwslam_preprocess opencv_imgcodecs)
