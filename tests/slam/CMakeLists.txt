# slam: System unit tests, and end-to-end runs on sequences rendered by fw_synth
# (fixtures from tests/sequences/CMakeLists.txt).
fwslam_add_gtest(test_slam_system SOURCES test_system.cc LIBS fwslam_slam fwslam_io TIMEOUT 120)

fwslam_add_gtest(test_slam_straight_clean SOURCES test_straight_clean.cc LIBS fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_straight_clean PROPERTIES FIXTURES_REQUIRED seq_straight_clean)

fwslam_add_gtest(test_slam_jitter SOURCES test_jitter.cc LIBS fwslam_slam fwslam_io LABELS e2e TIMEOUT 900)
set_tests_properties(test_slam_jitter PROPERTIES FIXTURES_REQUIRED seq_straight_flap8)

fwslam_add_gtest(test_slam_deterministic SOURCES test_deterministic.cc LIBS fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_deterministic PROPERTIES FIXTURES_REQUIRED seq_straight_clean)

fwslam_add_gtest(test_slam_relocalization SOURCES test_relocalization.cc LIBS fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_relocalization PROPERTIES FIXTURES_REQUIRED "seq_straight_flap8;seq_straight_clean")

fwslam_add_gtest(test_slam_rotation_prior SOURCES test_rotation_prior.cc LIBS fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_rotation_prior PROPERTIES FIXTURES_REQUIRED seq_straight_flap8)

fwslam_add_gtest(test_slam_initialization SOURCES test_initialization.cc LIBS fwslam_slam fwslam_io
                 LABELS e2e TIMEOUT 600)
set_tests_properties(test_slam_initialization PROPERTIES FIXTURES_REQUIRED seq_circle_jitter_720)
