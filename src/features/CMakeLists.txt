# features: ORB extractor, keypoint distribution and the 2D-2D matchers.
# Its headers expose cv::Mat, cv::KeyPoint (features2d) and core's types; the
# two-view geometry the matchers call is private.
fwslam_add_module(features
  SOURCES
    feature_matching.cc
    keypoint_distribution.cc
    orb_extractor.cc
  PUBLIC_LIBS fwslam_core opencv_core opencv_features2d
  PRIVATE_LIBS fwslam_geometry opencv_imgproc)
