cmake_minimum_required(VERSION 3.16)
project(FW-ORB-SLAM VERSION 0.1 LANGUAGES CXX)

# Monocular visual SLAM for flapping-wing flying robots. See README.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Executables land in <build>/bin so tests and scripts find them in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(FWSLAM_BUILD_TESTS "Build the GoogleTest suite" ON)
set(FWSLAM_SANITIZE "" CACHE STRING
    "Sanitizers to build with: empty, 'address,undefined' or 'thread'")

# libFuzzer executables of every parser (tests/fuzz, scripts/fuzz.sh): clang
# only; every object gets libFuzzer's coverage instrumentation, and the
# sanitizers default to address,undefined.
option(FWSLAM_FUZZ "Build the libFuzzer targets fuzz_<name> (needs clang++)" OFF)
if(FWSLAM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FWSLAM_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang, "
                        "this is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(NOT FWSLAM_SANITIZE)
    set(FWSLAM_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_compile_options(-Wall -Wextra)
# Hardware popcount for the Hamming distances of every matcher (all x86-64 CPUs
# since 2008; 4.3x faster all-pairs distances here).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_compile_options(-mpopcnt)
endif()
if(FWSLAM_SANITIZE)
  add_compile_options(-fsanitize=${FWSLAM_SANITIZE} -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${FWSLAM_SANITIZE})
  if(FWSLAM_SANITIZE MATCHES "undefined")
    # Undefined behaviour aborts the test that hits it instead of printing a
    # line nobody reads in a passing test's output.
    add_compile_options(-fno-sanitize-recover=undefined)
    add_link_options(-fno-sanitize-recover=undefined)
  endif()
  if(FWSLAM_SANITIZE MATCHES "address")
    # Under ASan Eigen stops assuming malloc alignment; Eigen objects allocated
    # in the uninstrumented libceres and freed in our code then look corrupted.
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()
# Sanitized binaries run 2-3x (ASan) to 5-15x (TSan) slower than Release; test
# and fixture timeouts registered through cmake/fwslam_helpers.cmake are
# multiplied by this so a slow but correct run is not reported as a failure.
if(FWSLAM_SANITIZE)
  set(FWSLAM_TEST_TIMEOUT_SCALE 10)
else()
  set(FWSLAM_TEST_TIMEOUT_SCALE 1)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio video
             calib3d features2d ximgproc)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
# Debian's FindGeographicLib sets variables only; give it the usual target.
if(NOT TARGET GeographicLib::GeographicLib)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
      IMPORTED_LOCATION "${GeographicLib_LIBRARIES}"
      INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}")
endif()
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32 of the binary formats (io/binary_archive.h).

include(cmake/fwslam_helpers.cmake)
if(FWSLAM_BUILD_TESTS)
  # Before any add_subdirectory, so tests registered next to their tool count.
  enable_testing()
endif()

# Our own SLAM-agnostic library: the bag-of-words vocabulary (target bow).
add_subdirectory(Thirdparty/bow)

# Modules, in dependency order: a module links only modules listed before it.
# io holds file formats only, so slam can use it; config (settings files into
# every module's options) sits above slam; app (what the executables share:
# run reporting) on top. Each one is src/<module>/CMakeLists.txt declaring
# fwslam_<module>; a missing one fails the configure.
set(FWSLAM_MODULES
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
    viewer)
foreach(module ${FWSLAM_MODULES})
  add_subdirectory(src/${module})
endforeach()

# The umbrella target `fwslam` that applications link.
add_library(fwslam INTERFACE)
list(TRANSFORM FWSLAM_MODULES PREPEND fwslam_ OUTPUT_VARIABLE FWSLAM_MODULE_TARGETS)
target_link_libraries(fwslam INTERFACE ${FWSLAM_MODULE_TARGETS})

add_subdirectory(Examples)

if(FWSLAM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
