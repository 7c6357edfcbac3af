fwslam_add_tool(fw_run_slam SOURCES fw_run_slam.cc LIBS fwslam_slam fwslam_io)
