# fwslam_add_module(NAME SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# Declares the library target fwslam_NAME with include/ as its public include
# directory. Link dependencies must point down the module order in the top-level
# CMakeLists.txt, so the link line enforces the layering.
function(fwslam_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(fwslam_${name} ${ARG_SOURCES})
  target_include_directories(fwslam_${name} PUBLIC
                             $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_link_libraries(fwslam_${name} PUBLIC ${ARG_PUBLIC_LIBS}
                        PRIVATE ${ARG_PRIVATE_LIBS})
endfunction()

# fwslam_add_gtest(NAME SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s])
# One GoogleTest executable registered with CTest as a single test (so a slow
# end-to-end fixture is rendered once per executable, not once per case).
function(fwslam_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} fwslam_test_main)
  target_compile_definitions(${name} PRIVATE
      FWSLAM_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
      FWSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      FWSLAM_TEST_DATA_DIR="${CMAKE_BINARY_DIR}/test_data")
  add_test(NAME ${name} COMMAND ${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * ${FWSLAM_TEST_TIMEOUT_SCALE}")
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

# fwslam_add_tool(NAME SOURCES ... LIBS ...): an executable in <build>/bin.
function(fwslam_add_tool name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
endfunction()

# fwslam_add_sequence_fixture(NAME fw_synth-arguments...)
# Renders a synthetic sequence into <build>/test_data/NAME once per ctest run,
# as the CTest fixture seq_NAME; tests that read it declare
#   set_tests_properties(my_test PROPERTIES FIXTURES_REQUIRED seq_NAME)
function(fwslam_add_sequence_fixture name)
  add_test(NAME render_${name}
           COMMAND fw_synth ${ARGN} --out ${CMAKE_BINARY_DIR}/test_data/${name})
  math(EXPR timeout "300 * ${FWSLAM_TEST_TIMEOUT_SCALE}")
  set_tests_properties(render_${name} PROPERTIES FIXTURES_SETUP seq_${name} TIMEOUT ${timeout})
endfunction()
