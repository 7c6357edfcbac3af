fwslam_add_tool(fw_vocab_train
  SOURCES fw_vocab_train.cc
  LIBS bow opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d)

# Place-recognition quality of vocabularies on a rendered sequence (figures in Vocabulary/README.md).
fwslam_add_tool(fw_vocab_eval
  SOURCES fw_vocab_eval.cc
  LIBS bow opencv_core opencv_imgcodecs opencv_features2d)
