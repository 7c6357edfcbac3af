# mono_fw: the FW-ORB-SLAM application (ORB-SLAM3's Examples/Monocular layout),
# built into <build>/bin.
fwslam_add_tool(mono_fw SOURCES mono_fw.cc LIBS fwslam_app fwslam_config fwslam_slam fwslam_io)
