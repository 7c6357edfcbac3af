# fw_stabilize: the preprocessing front-end alone over a sequence (settings
# from config, frames from io).
fwslam_add_tool(fw_stabilize
  SOURCES fw_stabilize.cc stabilization_report.cc
  LIBS fwslam_config fwslam_io fwslam_preprocess opencv_imgcodecs)
