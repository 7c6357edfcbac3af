fwslam_add_tool(fw_vocab_train
  SOURCES fw_vocab_train.cc
  LIBS bow opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d)
