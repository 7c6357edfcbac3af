# Executables: Monocular/ holds mono_fw (ORB-SLAM3's layout); every tool under
# Tools/ has a folder of its own with its own CMakeLists.txt, listed here.
add_subdirectory(Monocular)
foreach(tool fw_bench_features fw_bench_optimization fw_bench_preprocess fw_bench_reloc fw_bench_slam
             fw_geodetic fw_stabilize fw_synth fw_vocab_train)
  add_subdirectory(Tools/${tool})
endforeach()
