# Executables: Monocular/ holds mono_fw (ORB-SLAM3's layout); every tool under
# Tools/ has a folder of its own with its own CMakeLists.txt. Each is listed:
# a missing one fails the configure instead of silently dropping a binary the
# tests and scripts call.
add_subdirectory(Monocular)

set(FWSLAM_TOOLS
    fw_bench_features
    fw_bench_optimization
    fw_bench_preprocess
    fw_bench_reloc
    fw_bench_slam
    fw_geodetic
    fw_stabilize
    fw_synth
    fw_vocab_train)
foreach(tool ${FWSLAM_TOOLS})
  add_subdirectory(Tools/${tool})
endforeach()
