fwslam_add_tool(fw_synth
  SOURCES fw_synth.cc
  LIBS fwslam_synth)
