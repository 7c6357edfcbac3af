# fuzz: every parser of outside data behind one entry (fuzz_targets.h). Always
# built: the corpus replay test (any compiler) and the seed writer. With
# -DFWSLAM_FUZZ=ON (clang): one libFuzzer executable per target, fuzz_<name>,
# run by scripts/fuzz.sh. The list below must match FuzzTargets() (a test checks).
set(FWSLAM_FUZZ_TARGETS settings times_txt rgb_txt gps_csv enu_track tum_trajectory
                        vocabulary vocabulary_tree atlas atlas_payload)

add_library(fwslam_fuzz_targets STATIC fuzz_targets.cc text_targets.cc binary_targets.cc)
target_link_libraries(fwslam_fuzz_targets PUBLIC fwslam_config fwslam_io fwslam_slam fwslam_place_recognition
                      fwslam_map ZLIB::ZLIB opencv_core)

fwslam_add_gtest(test_fuzz_corpus SOURCES test_fuzz_corpus.cc LIBS fwslam_fuzz_targets TIMEOUT 120)
list(JOIN FWSLAM_FUZZ_TARGETS "," fuzz_target_list)
target_compile_definitions(test_fuzz_corpus PRIVATE FWSLAM_FUZZ_TARGET_LIST="${fuzz_target_list}")

# build/bin/fuzz_make_seeds tests/fuzz/corpus writes the binary seeds again.
fwslam_add_tool(fuzz_make_seeds SOURCES make_seeds.cc LIBS fwslam_fuzz_targets bow)

if(FWSLAM_FUZZ)
  set(fuzz_executables)
  foreach(name ${FWSLAM_FUZZ_TARGETS})
    add_executable(fuzz_${name} libfuzzer_main.cc)
    target_compile_definitions(fuzz_${name} PRIVATE FWSLAM_FUZZ_TARGET="${name}")
    target_link_libraries(fuzz_${name} PRIVATE fwslam_fuzz_targets)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    list(APPEND fuzz_executables fuzz_${name})
  endforeach()
  add_custom_target(fuzz_all DEPENDS ${fuzz_executables})
endif()
