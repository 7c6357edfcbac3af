# mono_fw: the FW-ORB-SLAM application (ORB-SLAM3's Examples/Monocular layout),
# built into <build>/bin.
fwslam_add_tool(mono_fw SOURCES mono_fw.cc mono_fw_outputs.cc LIBS fwslam_app fwslam_config fwslam_slam fwslam_io fwslam_viewer)
# report.html is made by the repository's scripts/report.py (FWSLAM_REPORT_SCRIPT overrides it at run time).
target_compile_definitions(mono_fw PRIVATE FWSLAM_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/report.py")
