# Checks that every #include of the library points down the layer order (README, "Layers"):
# a file of include/dmg/<layer>/ or src/<layer>/ may include only the public headers
# (dmg/<l>/...) and private headers (<l>/detail/...) of the layers it is allowed below.
# Run as a test: cmake -DSOURCE_DIR=<repository> -P cmake/check_layers.cmake
cmake_minimum_required(VERSION 3.25)
# io is the adapter at the edge: above the scene, the grid and arms, beside the OMPL layers,
# which never include it (nor does cspace or arm): the grid, the checkers and the planners
# build and test without any file reader or writer.
set(order core transform geometry arm scene cspace io ompl/se2 ompl/arm)
set(allowed_core core)
set(allowed_transform core transform)
set(allowed_geometry core geometry)
set(allowed_arm core transform geometry arm)
set(allowed_scene core geometry scene)
set(allowed_cspace core transform geometry scene cspace)
set(allowed_io core transform geometry arm scene cspace io)
set(allowed_ompl/se2 core transform geometry scene cspace ompl/se2)
set(allowed_ompl/arm core transform geometry arm scene cspace ompl/se2 ompl/arm)

set(violations "")
set(files_checked 0)
foreach(layer IN LISTS order)
  file(GLOB_RECURSE files
       "${SOURCE_DIR}/include/dmg/${layer}/*.hpp"
       "${SOURCE_DIR}/src/${layer}/*.hpp" "${SOURCE_DIR}/src/${layer}/*.cpp")
  foreach(f IN LISTS files)
    math(EXPR files_checked "${files_checked} + 1")
    file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]")
    foreach(line IN LISTS lines)
      set(target "")
      if(line MATCHES "[\"<]dmg/(ompl/[a-z0-9_]+|[a-z0-9_]+)/[^\">]+[\">]")
        set(target ${CMAKE_MATCH_1})
      elseif(line MATCHES "\"(ompl/[a-z0-9_]+|[a-z0-9_]+)/detail/[^\"]+\"")
        set(target ${CMAKE_MATCH_1})
      endif()
      if(target STREQUAL "" OR NOT target IN_LIST order)
        continue()
      endif()
      if(NOT target IN_LIST allowed_${layer})
        file(RELATIVE_PATH rel "${SOURCE_DIR}" "${f}")
        string(STRIP "${line}" line)
        string(APPEND violations "  ${rel} (${layer}) includes ${target}: ${line}\n")
      endif()
    endforeach()
  endforeach()
endforeach()
if(files_checked LESS 50)
  message(FATAL_ERROR "check_layers: only ${files_checked} files found under ${SOURCE_DIR}: wrong SOURCE_DIR?")
endif()
if(violations)
  message(FATAL_ERROR "check_layers: includes that point up or across the layer order:\n${violations}")
endif()
message(STATUS "check_layers: ${files_checked} files, every include points down")
