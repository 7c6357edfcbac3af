# preprocess: the front-end before ORB extraction (FFT video stabilizer,
# contrast enhancer, colour balance) and its one-ahead pipeline stage.
# Its headers expose cv::Mat, core's types and geometry's CameraModel; the
# OpenCV modules that do the work stay private.
fwslam_add_module(preprocess
  SOURCES
    color_balance.cc
    contrast_enhancer.cc
    flapping_estimator.cc
    flapping_harmonics.cc
    frame_buffer_pool.cc
    path_filter.cc
    preprocessing_stage.cc
    preprocessor.cc
    rotation_fit.cc
    video_stabilizer.cc
    virtual_camera_warper.cc
  PUBLIC_LIBS fwslam_core fwslam_geometry opencv_core
  PRIVATE_LIBS opencv_imgproc opencv_video opencv_ximgproc)
