file(GLOB FWSLAM_MAP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
fwslam_add_module(map
  SOURCES ${FWSLAM_MAP_SOURCES}
  PUBLIC_LIBS fwslam_core fwslam_geometry opencv_core)
