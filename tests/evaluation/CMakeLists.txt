# Tests of the trajectory evaluation: scripts/evaluate_ate.py (Python
# unittest, one CTest test per module). The Python tests call fw_geodetic
# (Examples/Tools/fw_geodetic); its GPS CSV reader is tested in tests/io.

set(FWSLAM_EVAL_PYTHON /usr/bin/python3)  # the interpreter with numpy and matplotlib
set(FWSLAM_EVAL_PYTHON_TESTS test_alignment test_association test_atomic_file test_benchmark test_evaluate_ate test_gps
    test_input_errors test_report test_speed_summary)
foreach(module ${FWSLAM_EVAL_PYTHON_TESTS})
  add_test(NAME eval_${module}
           COMMAND ${FWSLAM_EVAL_PYTHON} -m unittest ${module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(eval_${module} PROPERTIES
      TIMEOUT 120
      LABELS evaluation
      ENVIRONMENT "FWSLAM_BIN_DIR=$<TARGET_FILE_DIR:fw_geodetic>;\
FWSLAM_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()
