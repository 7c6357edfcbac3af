fwslam_add_tool(fw_bench_reloc SOURCES fw_bench_reloc.cc LIBS fwslam_slam fwslam_io)
