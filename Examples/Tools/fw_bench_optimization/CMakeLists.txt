fwslam_add_tool(fw_bench_optimization
  SOURCES main.cc
  LIBS fwslam_optimization)
