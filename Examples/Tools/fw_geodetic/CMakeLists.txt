# fw_geodetic: WGS84 <-> local ENU with GeographicLib::LocalCartesian (used by
# scripts/evaluate_ate.py). Debian's FindGeographicLib sets variables, newer
# GeographicLib configs export a target; accept either.
if(TARGET GeographicLib::GeographicLib)
  set(FW_GEODETIC_GEOGRAPHICLIB GeographicLib::GeographicLib)
else()
  set(FW_GEODETIC_GEOGRAPHICLIB ${GeographicLib_LIBRARIES})
endif()
fwslam_add_tool(fw_geodetic
  SOURCES fw_geodetic.cc gps_csv.cc
  LIBS fwslam_core ${FW_GEODETIC_GEOGRAPHICLIB})
target_include_directories(fw_geodetic PRIVATE ${GeographicLib_INCLUDE_DIRS})
