# ORB features: extractor, keypoint distribution and the 2D-2D matchers.
file(GLOB FWSLAM_FEATURES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
fwslam_add_module(features
  SOURCES ${FWSLAM_FEATURES_SOURCES}
  PUBLIC_LIBS fwslam_core fwslam_geometry opencv_core opencv_features2d
  PRIVATE_LIBS opencv_imgproc)
