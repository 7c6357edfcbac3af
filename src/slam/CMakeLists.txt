# slam: System, the FrontEnd, Tracking and its parts, LocalMapping and
# LoopClosing (the ORB-SLAM3 threads). Every dependency is PUBLIC: the
# headers expose each of them (options, map entities, matchers, stages).
fwslam_add_module(slam
  SOURCES
    atlas_file.cc
    essential_graph.cc
    front_end.cc
    frame_tracker.cc
    keyframe_inserter.cc
    local_mapping.cc
    loop_closing.cc
    loop_correction.cc
    loop_merging.cc
    loop_verification.cc
    map_data_codec.cc
    map_merging.cc
    map_optimization.cc
    monocular_initializer.cc
    motion_model.cc
    relocalizer.cc
    scale_monitor.cc
    slam_options.cc
    system.cc
    tracking.cc
    trajectory_recorder.cc
    visual_odometry.cc
  PUBLIC_LIBS fwslam_core fwslam_geometry fwslam_preprocess fwslam_features fwslam_map
              fwslam_matching fwslam_optimization fwslam_place_recognition fwslam_io Threads::Threads
  PRIVATE_LIBS ZLIB::ZLIB)
