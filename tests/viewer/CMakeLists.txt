# viewer: the live web viewer's stream (messages, broadcaster, server) and,
# end to end, mono_fw --viewer and report.html opened in Debian's headless
# Chromium (viewer_browser.cjs, through playwright-core from npm).
fwslam_add_gtest(test_viewer SOURCES test_viewer_messages.cc test_viewer_stream.cc LIBS fwslam_viewer TIMEOUT 120)

# In the browser: Node.js runs tests/viewer/browser/viewer_e2e.cjs with
# playwright-core (tests/viewer/browser/package.json), which scripts/setup.sh
# installs into <build>/browser_tests with npm, and drives Debian's
# /usr/bin/chromium (apt package chromium, also installed by setup.sh). The
# screenshots stay in <build>/test_artifacts/viewer/. Serial: it times a live
# run against a page rendering on the CPU, which a neighbour test would starve.
find_program(FWSLAM_NODE node)
if(NOT FWSLAM_NODE)
  message(FATAL_ERROR "node not found: the viewer's browser test needs Node.js (bash scripts/setup.sh installs it)")
endif()
set(FWSLAM_BROWSER_TESTS ${CMAKE_BINARY_DIR}/browser_tests)
add_test(NAME viewer_browser
         COMMAND ${FWSLAM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/viewer_e2e.cjs
                 $<TARGET_FILE:mono_fw> ${PROJECT_SOURCE_DIR}/Vocabulary/fw_orb_vocab.bin
                 ${CMAKE_BINARY_DIR}/test_data/straight_flap8/camera.yaml ${CMAKE_BINARY_DIR}/test_data/straight_flap8
                 ${CMAKE_BINARY_DIR}/test_data/viewer_browser ${CMAKE_BINARY_DIR}/test_artifacts/viewer 300)
math(EXPR viewer_browser_timeout "300 * ${FWSLAM_TEST_TIMEOUT_SCALE}")
set_tests_properties(viewer_browser PROPERTIES
    ENVIRONMENT "FWSLAM_NODE_MODULES=${FWSLAM_BROWSER_TESTS}/node_modules;FWSLAM_TIMEOUT_SCALE=${FWSLAM_TEST_TIMEOUT_SCALE}"
    FIXTURES_REQUIRED seq_straight_flap8
    LABELS "e2e;browser"
    RUN_SERIAL TRUE
    TIMEOUT ${viewer_browser_timeout})
