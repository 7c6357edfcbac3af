# io sits above the algorithm modules: it parses settings into their config
# structs and reads/writes sequences and trajectories.
file(GLOB FWSLAM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
set(FWSLAM_IO_LIBS fwslam_core fwslam_geometry opencv_core opencv_imgproc opencv_imgcodecs
    opencv_videoio Threads::Threads)
foreach(module preprocess features map slam)
  if(TARGET fwslam_${module})
    list(APPEND FWSLAM_IO_LIBS fwslam_${module})
  endif()
endforeach()
fwslam_add_module(io
  SOURCES ${FWSLAM_IO_SOURCES}
  PUBLIC_LIBS ${FWSLAM_IO_LIBS})
