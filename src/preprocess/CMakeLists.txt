file(GLOB FWSLAM_PREPROCESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
fwslam_add_module(preprocess
  SOURCES ${FWSLAM_PREPROCESS_SOURCES}
  PUBLIC_LIBS fwslam_core fwslam_geometry opencv_core opencv_imgproc opencv_video opencv_ximgproc)
