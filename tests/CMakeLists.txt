find_package(GTest REQUIRED)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test_data)

# Each module owns tests/<module>/CMakeLists.txt.
file(GLOB FWSLAM_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${FWSLAM_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
