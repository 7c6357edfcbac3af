fwslam_add_tool(fw_bench_preprocess
  SOURCES fw_bench_preprocess.cc
  LIBS fwslam_config fwslam_preprocess)
