# fw_geodetic: WGS84 <-> local ENU with GeographicLib::LocalCartesian (used by
# scripts/evaluate_ate.py).
fwslam_add_tool(fw_geodetic
  SOURCES fw_geodetic.cc
  LIBS fwslam_io GeographicLib::GeographicLib)
