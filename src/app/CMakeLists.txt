# app: what the executables share: run reporting (stats.json, the end-of-run
# summary, the front-end record behind report.html and running scripts/report.py).
fwslam_add_module(app
  SOURCES run_stats.cc front_end_record.cc html_report.cc
  PUBLIC_LIBS fwslam_core fwslam_slam
  PRIVATE_LIBS fwslam_io opencv_imgproc opencv_imgcodecs)
