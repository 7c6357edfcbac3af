fwslam_add_tool(fw_bench_features
  SOURCES fw_bench_features.cc
  LIBS fwslam_features opencv_imgproc opencv_imgcodecs)
# The procedural test texture is shared with tests/features.
target_include_directories(fw_bench_features PRIVATE ${PROJECT_SOURCE_DIR}/tests/features)
