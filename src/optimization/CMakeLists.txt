# optimization: every nonlinear least-squares problem of the SLAM system
# (motion-only pose optimization, local and full bundle adjustment) on plain
# data structures, solved with Ceres. Links only modules below it.
file(GLOB FWSLAM_OPTIMIZATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
fwslam_add_module(optimization
  SOURCES ${FWSLAM_OPTIMIZATION_SOURCES}
  PUBLIC_LIBS fwslam_core fwslam_geometry Ceres::ceres)
