# docs: the README's Architecture section names only classes, files, targets,
# executables, threads and settings keys that exist (check_architecture.py),
# and the checker itself reports each kind of made-up name (its unittest).
set(FWSLAM_DOCS_PYTHON /usr/bin/python3)
add_test(NAME docs_architecture
         COMMAND ${FWSLAM_DOCS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_architecture.py
                 --root ${PROJECT_SOURCE_DIR})
add_test(NAME docs_check_architecture
         COMMAND ${FWSLAM_DOCS_PYTHON} -m unittest test_check_architecture
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(docs_architecture docs_check_architecture PROPERTIES
    TIMEOUT 60
    LABELS docs
    ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
