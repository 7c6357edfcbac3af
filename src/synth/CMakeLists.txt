# The synthetic flapping-wing sequence renderer (fw_synth's library).
file(GLOB FWSLAM_SYNTH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
fwslam_add_module(synth
  SOURCES ${FWSLAM_SYNTH_SOURCES}
  PUBLIC_LIBS fwslam_core fwslam_geometry fwslam_io opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE_LIBS GeographicLib::GeographicLib)
