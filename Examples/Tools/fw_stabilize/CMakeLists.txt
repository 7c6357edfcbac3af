# Needs the settings loader and sequence reader of the io module.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/include/fwslam/io/image_sequence.h)
  return()
endif()
fwslam_add_tool(fw_stabilize
  SOURCES fw_stabilize.cc stabilization_report.cc
  LIBS fwslam_io fwslam_preprocess opencv_imgcodecs)
