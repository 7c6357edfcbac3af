find_package(GTest REQUIRED)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test_data)

# The entry point every test executable links (fwslam_add_gtest): GoogleTest's
# main plus the FWSLAM_TEST_OPENCV_THREADS switch the sanitizer script uses.
add_library(fwslam_test_main STATIC testing/test_main.cc)
target_link_libraries(fwslam_test_main PUBLIC GTest::gtest PRIVATE opencv_core)

# Each module owns tests/<module>/CMakeLists.txt; every test folder is listed
# here, so a missing one fails the configure instead of dropping its tests.
# sequences/ renders the fixtures the end-to-end tests read; module_direction/
# checks the layering; docs/ checks the README; fuzz/ replays the fuzz corpus (and builds the
# libFuzzer targets with FWSLAM_FUZZ); testing/ (the shared main) and sanitizers/ (suppressions) hold no tests.
set(FWSLAM_TEST_DIRS
    sequences
    core
    geometry
    preprocess
    features
    map
    matching
    optimization
    place_recognition
    io
    slam
    config
    synth
    app
    viewer
    evaluation
    vocabulary
    fuzz
    module_direction
    docs)
foreach(dir ${FWSLAM_TEST_DIRS})
  add_subdirectory(${dir})
endforeach()
