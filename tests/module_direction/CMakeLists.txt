# The module layering as a test (STYLE.md, "Architecture you can see"):
#  - no header under include/fwslam/io includes a header of a module above it
#    (slam, map, config, preprocess, features, app, ...);
#  - fw_synth, the renderer, links neither Ceres nor fwslam_slam.
# The link closure is computed here at configure time from the targets' link
# properties (the same for every generator) and written to a file that
# module_direction.py reads.

# Appends to ${out} every target and library `target` links, transitively
# (LINK_LIBRARIES of the target, INTERFACE_LINK_LIBRARIES of what it links;
# $<LINK_ONLY:x> of static libraries counts: it is linked).
function(fwslam_link_closure target out)
  set(seen "")
  set(pending ${target})
  while(pending)
    list(POP_FRONT pending item)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
    if(item STREQUAL "" OR item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${item})
    if(TARGET ${item})
      get_target_property(aliased ${item} ALIASED_TARGET)
      if(aliased)
        list(APPEND pending ${aliased})
      endif()
      get_target_property(type ${item} TYPE)
      if(NOT type STREQUAL "INTERFACE_LIBRARY")
        get_target_property(direct ${item} LINK_LIBRARIES)
        if(direct)
          list(APPEND pending ${direct})
        endif()
      endif()
      get_target_property(interface ${item} INTERFACE_LINK_LIBRARIES)
      if(interface)
        list(APPEND pending ${interface})
      endif()
    endif()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

fwslam_link_closure(fw_synth FW_SYNTH_LINKS)
string(REPLACE ";" "\n" FW_SYNTH_LINKS_TEXT "${FW_SYNTH_LINKS}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fw_synth_links.txt "${FW_SYNTH_LINKS_TEXT}\n")

add_test(NAME module_direction
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/module_direction.py
                 --include-dir ${PROJECT_SOURCE_DIR}/include
                 --fw-synth-links ${CMAKE_CURRENT_BINARY_DIR}/fw_synth_links.txt)
set_tests_properties(module_direction PROPERTIES TIMEOUT 60 LABELS architecture)
