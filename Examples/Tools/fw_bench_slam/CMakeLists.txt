fwslam_add_tool(fw_bench_slam SOURCES fw_bench_slam.cc thread_cpu.cc LIBS fwslam_config fwslam_slam fwslam_io)
