# app: mono_fw end to end (fixture seq_straight_flap8 from tests/sequences;
# its stats.json comes from app/run_stats) and mono_fw on bad input.

fwslam_add_gtest(test_app_mono_fw_inputs SOURCES test_mono_fw_inputs.cc LIBS fwslam_io TIMEOUT 120)
add_dependencies(test_app_mono_fw_inputs mono_fw)

fwslam_add_gtest(test_app_mono_fw SOURCES test_mono_fw.cc LIBS fwslam_io LABELS e2e TIMEOUT 300)
add_dependencies(test_app_mono_fw mono_fw fw_geodetic)
set_tests_properties(test_app_mono_fw PROPERTIES FIXTURES_REQUIRED seq_straight_flap8)

# Issue #17: map merging through mono_fw (the circle with a gap, threaded):
# stats.json's merge report, and MapMerging.enable 0 from a settings file.
fwslam_add_gtest(test_app_mono_fw_merge SOURCES test_mono_fw_merge.cc LIBS fwslam_io LABELS e2e TIMEOUT 300)
add_dependencies(test_app_mono_fw_merge mono_fw)
set_tests_properties(test_app_mono_fw_merge PROPERTIES FIXTURES_REQUIRED seq_circle_gap_jitter)
