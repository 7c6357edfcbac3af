# matching: ORBmatcher's searches between frames, keyframes and map points.
# Its headers expose the map's entities; descriptor distances (features) and
# epipolar geometry (geometry) are used in its sources only.
fwslam_add_module(matching
  SOURCES
    orb_matcher.cc
    two_view_search.cc
  PUBLIC_LIBS fwslam_core fwslam_map
  PRIVATE_LIBS fwslam_geometry fwslam_features)
