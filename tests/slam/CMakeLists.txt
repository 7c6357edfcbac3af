# slam: System unit tests, and end-to-end runs on sequences rendered by fw_synth
# (fixtures from tests/sequences/CMakeLists.txt).
fwslam_add_gtest(test_slam_system SOURCES test_system.cc LIBS fwslam_config fwslam_slam fwslam_io TIMEOUT 120)

fwslam_add_gtest(test_slam_straight_clean SOURCES test_straight_clean.cc LIBS fwslam_config fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_straight_clean PROPERTIES FIXTURES_REQUIRED seq_straight_clean)

fwslam_add_gtest(test_slam_jitter SOURCES test_jitter.cc LIBS fwslam_config fwslam_slam fwslam_io LABELS e2e TIMEOUT 900)
set_tests_properties(test_slam_jitter PROPERTIES FIXTURES_REQUIRED seq_straight_flap8)

# Issue #18: the enhancer on dark-alternating light (two flights, four threaded runs each).
fwslam_add_gtest(test_slam_dark_illumination SOURCES test_dark_illumination.cc LIBS fwslam_config fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 900)
set_tests_properties(test_slam_dark_illumination PROPERTIES
  FIXTURES_REQUIRED "seq_straight_dark_alternating;seq_straight_dark_auto_exposure")

fwslam_add_gtest(test_slam_deterministic SOURCES test_deterministic.cc LIBS fwslam_config fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_deterministic PROPERTIES FIXTURES_REQUIRED seq_straight_clean)

fwslam_add_gtest(test_slam_relocalization SOURCES test_relocalization.cc LIBS fwslam_config fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_relocalization PROPERTIES FIXTURES_REQUIRED "seq_straight_flap8;seq_straight_clean")

fwslam_add_gtest(test_slam_rotation_prior SOURCES test_rotation_prior.cc LIBS fwslam_config fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_rotation_prior PROPERTIES FIXTURES_REQUIRED seq_straight_flap8)

fwslam_add_gtest(test_slam_keyframe_lifetime SOURCES test_keyframe_lifetime.cc
                 LIBS fwslam_config fwslam_slam fwslam_io LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_keyframe_lifetime PROPERTIES FIXTURES_REQUIRED seq_straight_clean)

fwslam_add_gtest(test_slam_initialization SOURCES test_initialization.cc LIBS fwslam_config fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_initialization PROPERTIES FIXTURES_REQUIRED
                     "seq_circle_jitter_720;seq_circle_jitter_720_narrow;seq_circle_jitter_720_wide")

# Loop closing: four runs of a few hundred frames each; one CTest entry per
# test so that ctest -j2 runs them side by side and each stays near a minute.
add_executable(test_slam_loop_closing test_loop_closing.cc)
target_link_libraries(test_slam_loop_closing PRIVATE fwslam_config fwslam_slam fwslam_io fwslam_test_main)
target_compile_definitions(test_slam_loop_closing PRIVATE FWSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           FWSLAM_TEST_DATA_DIR="${CMAKE_BINARY_DIR}/test_data")
math(EXPR loop_timeout "600 * ${FWSLAM_TEST_TIMEOUT_SCALE}")
foreach(case CircleLoopIsClosedAndRemovesTheDrift ThreadedRunKeepsOneConsistentMap DeterministicWithLoopsIsBitIdentical
             NoLoopOnAStraightFlight JitteredCircleClosesTheLoopInEveryThreadedRun FigureEightClosesTheLoopAtItsCrossing)
  add_test(NAME test_slam_loop_closing_${case} COMMAND test_slam_loop_closing --gtest_filter=SlamLoopClosing.${case})
  set_tests_properties(test_slam_loop_closing_${case} PROPERTIES TIMEOUT ${loop_timeout} LABELS e2e
                       FIXTURES_REQUIRED "seq_circle_loop;seq_straight_clean;seq_circle_loop_jitter;seq_figure8_jitter")
endforeach()
# The threaded runs (the loop found by the last keyframes of a flight that ends
# over its start) run alone, with the cores a user's run has: beside another
# threaded test under ctest -j2 the mapper made 105 keyframes instead of 108
# and one run of three missed the loop (fresh-clone CI, 2026-12-22).
set_tests_properties(test_slam_loop_closing_JitteredCircleClosesTheLoopInEveryThreadedRun
                     test_slam_loop_closing_FigureEightClosesTheLoopAtItsCrossing
                     test_slam_loop_closing_ThreadedRunKeepsOneConsistentMap PROPERTIES RUN_SERIAL TRUE)

# Issue #17: the atlas file (save, read back, load, relocalize into it, bad files).
fwslam_add_gtest(test_slam_atlas_file SOURCES test_atlas_file.cc LIBS fwslam_config fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_atlas_file PROPERTIES FIXTURES_REQUIRED seq_straight_clean)

# Issue #17: localization-only mode against a loaded map (flight A clean, flight B jittered over the same ground).
fwslam_add_gtest(test_slam_localization SOURCES test_localization.cc LIBS fwslam_config fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 900)
set_tests_properties(test_slam_localization PROPERTIES
  FIXTURES_REQUIRED "seq_straight_clean;seq_straight_clean_jittered")

# Issue #20: the motion model's velocity over the real time step (unit), and
# frames as cameras deliver them end to end (dropped frames, refused timestamps).
fwslam_add_gtest(test_slam_motion_model SOURCES test_motion_model.cc LIBS fwslam_slam TIMEOUT 60)
fwslam_add_gtest(test_slam_timestamps SOURCES test_timestamps.cc LIBS fwslam_config fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_timestamps PROPERTIES FIXTURES_REQUIRED "seq_straight_flap8;seq_straight_clean")

# Issue #18: the scale self-check (unit) and a scale that holds / a collapse that is found (end to end).
fwslam_add_gtest(test_scale_monitor SOURCES test_scale_monitor.cc LIBS fwslam_slam TIMEOUT 60)
add_executable(test_slam_scale test_scale.cc)
target_link_libraries(test_slam_scale PRIVATE fwslam_config fwslam_slam fwslam_io fwslam_test_main)
target_compile_definitions(test_slam_scale PRIVATE FWSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           FWSLAM_TEST_DATA_DIR="${CMAKE_BINARY_DIR}/test_data")
math(EXPR scale_timeout "600 * ${FWSLAM_TEST_TIMEOUT_SCALE}")
foreach(case LowFlightWithHorizonAndTallBuildingsKeepsItsScale CollapsingMapIsReportedAndDropped
             HealthyJitteredFlightRaisesNoWarning)
  add_test(NAME test_slam_scale_${case} COMMAND test_slam_scale --gtest_filter=SlamScale.${case})
  set_tests_properties(test_slam_scale_${case} PROPERTIES TIMEOUT ${scale_timeout} LABELS e2e
                       FIXTURES_REQUIRED "seq_low_horizon_towns;seq_straight_dark_auto_exposure;seq_straight_flap8")
endforeach()

# Issue #17 (map merging): the circle with a gap, one CTest entry per case.
# The threaded case runs three times (the merge must not depend on the
# threads' timing), alone like the threaded loop tests.
add_executable(test_slam_map_merging test_map_merging.cc)
target_link_libraries(test_slam_map_merging PRIVATE fwslam_config fwslam_slam fwslam_io fwslam_test_main)
target_compile_definitions(test_slam_map_merging PRIVATE FWSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           FWSLAM_TEST_DATA_DIR="${CMAKE_BINARY_DIR}/test_data")
math(EXPR merge_timeout "600 * ${FWSLAM_TEST_TIMEOUT_SCALE}")
foreach(case ThreadedRunMergesTheMapsAcrossTheGap DeterministicRunWithAMergeIsBitIdentical FlightStartingAwayFromALoadedMapIsMergedIntoIt)
  set(repeat "")
  # Once under a sanitizer (5-15x slower): the thread checks need one run.
  if(case STREQUAL "ThreadedRunMergesTheMapsAcrossTheGap" AND NOT FWSLAM_SANITIZE)
    set(repeat --gtest_repeat=3)
  endif()
  add_test(NAME test_slam_map_merging_${case}
           COMMAND test_slam_map_merging --gtest_filter=SlamMapMerging.${case} ${repeat})
  set_tests_properties(test_slam_map_merging_${case} PROPERTIES TIMEOUT ${merge_timeout} LABELS e2e
                       FIXTURES_REQUIRED seq_circle_gap_jitter)
endforeach()
set_tests_properties(test_slam_map_merging_ThreadedRunMergesTheMapsAcrossTheGap PROPERTIES RUN_SERIAL TRUE)
