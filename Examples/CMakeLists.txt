# Executables: Monocular/ holds mono_fw (ORB-SLAM3's layout); every tool under
# Tools/ has a folder of its own with its own CMakeLists.txt.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Monocular/CMakeLists.txt)
  add_subdirectory(Monocular)
endif()
file(GLOB FWSLAM_TOOL_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/Tools/*)
foreach(dir ${FWSLAM_TOOL_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
