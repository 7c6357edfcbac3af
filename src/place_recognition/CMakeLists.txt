# place_recognition: the ORB vocabulary adapter, the keyframe database,
# bag-of-words matching and the relocalization query.
# Its headers expose the map's entities, bow's vectors and cv::Mat; core's
# errors and features' descriptor distances are used in its sources only.
fwslam_add_module(place_recognition
  SOURCES
    bow_matcher.cc
    key_frame_database.cc
    orb_vocabulary.cc
    relocalization_query.cc
  PUBLIC_LIBS fwslam_map bow opencv_core
  PRIVATE_LIBS fwslam_core fwslam_features)
