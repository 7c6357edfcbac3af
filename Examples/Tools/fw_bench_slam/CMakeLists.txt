fwslam_add_tool(fw_bench_slam SOURCES fw_bench_slam.cc LIBS fwslam_slam fwslam_io)
