# io: file formats only (image sequences and their prefetcher, TUM
# trajectories, GPS CSV, PLY, JSON, the checksummed binary container). Knows
# nothing of SLAM: it links core and nothing else of ours (tests/module_direction
# checks it), so slam and the renderer can use it.
fwslam_add_module(io
  SOURCES atomic_file.cc binary_archive.cc gps_csv.cc image_sequence.cc json_writer.cc ply_writer.cc sequence_prefetcher.cc
          trajectory_io.cc
  PUBLIC_LIBS fwslam_core opencv_core Threads::Threads
  PRIVATE_LIBS ZLIB::ZLIB opencv_imgproc opencv_imgcodecs opencv_videoio)
