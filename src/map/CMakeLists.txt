# map: the entities (Frame, KeyFrame, MapPoint), the Map that owns them, the
# Atlas of maps, and MapBuilder (a Map from plain data and back).
# feature_set.h exposes OpenCV and the camera model, map_point.h the
# descriptor helpers of features: all PUBLIC.
fwslam_add_module(map
  SOURCES
    atlas.cc
    feature_set.cc
    frame.cc
    key_frame.cc
    map.cc
    map_builder.cc
    map_point.cc
  PUBLIC_LIBS fwslam_core fwslam_geometry fwslam_features opencv_core)
