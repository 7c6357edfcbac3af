file(GLOB FWSLAM_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
fwslam_add_module(geometry
  SOURCES ${FWSLAM_GEOMETRY_SOURCES}
  PUBLIC_LIBS fwslam_core opencv_core opencv_calib3d Threads::Threads)
