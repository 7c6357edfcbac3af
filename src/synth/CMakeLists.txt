# The synthetic flapping-wing sequence renderer (fw_synth's library). Links no
# SLAM module and no Ceres (tests/module_direction checks it): io for the
# ground-truth trajectory, features for the ORB defaults it writes to camera.yaml.
fwslam_add_module(synth
  SOURCES render_sequence.cc synth_options.cc synth_renderer.cc synth_scene.cc synth_textures.cc
          synth_trajectory.cc
  PUBLIC_LIBS fwslam_core fwslam_geometry opencv_core opencv_imgproc
  PRIVATE_LIBS fwslam_io fwslam_features opencv_imgcodecs GeographicLib::GeographicLib)
