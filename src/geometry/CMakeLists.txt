# geometry: camera models and their factory, two-view and PnP/Sim(3) solvers.
fwslam_add_module(geometry
  SOURCES camera_factory.cc camera_keys.cc camera_model.cc kannala_brandt_camera.cc pnp.cc sim3_solver.cc
          two_view_geometry.cc two_view_models.cc two_view_reconstruction.cc
  PUBLIC_LIBS fwslam_core opencv_core opencv_calib3d Threads::Threads)
