# slam: System, Tracking, LocalMapping, LoopClosing (the ORB-SLAM3 threads).
file(GLOB FWSLAM_SLAM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
fwslam_add_module(slam
  SOURCES ${FWSLAM_SLAM_SOURCES}
  PUBLIC_LIBS fwslam_core fwslam_geometry fwslam_preprocess fwslam_features fwslam_map
              fwslam_matching fwslam_optimization fwslam_place_recognition fwslam_io Threads::Threads)
