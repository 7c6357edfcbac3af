find_package(GTest REQUIRED)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test_data)

# The entry point every test executable links (fwslam_add_gtest): GoogleTest's
# main plus the FWSLAM_TEST_OPENCV_THREADS switch the sanitizer script uses.
add_library(fwslam_test_main STATIC testing/test_main.cc)
target_link_libraries(fwslam_test_main PUBLIC GTest::gtest PRIVATE opencv_core)

# Each module owns tests/<module>/CMakeLists.txt.
file(GLOB FWSLAM_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${FWSLAM_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
