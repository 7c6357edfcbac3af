# optimization: every nonlinear least-squares problem of the SLAM system
# (motion-only pose optimization, local and full bundle adjustment, Sim(3) and
# pose-graph optimization) on plain data structures, solved with Ceres. Links
# only modules below it. Its headers expose Ceres' manifolds and cost functions
# and geometry's camera models and Sim(3), so all three are public.
fwslam_add_module(optimization
  SOURCES
    bundle_adjustment.cc
    pose_graph.cc
    pose_optimization.cc
    pose_parameterization.cc
    reprojection_error.cc
    sim3_optimization.cc
    sim3_parameterization.cc
    synthetic_scene.cc
  PUBLIC_LIBS fwslam_core fwslam_geometry Ceres::ceres)
