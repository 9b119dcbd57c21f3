# ctest driver: install the built tree into a scratch prefix, then configure, build and run
# the consumer project against it. Variables: BUILD_DIR, SOURCE_DIR, WORK_DIR, OMPL_DIR.
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
# The consumer's find_dependency(ompl) must find the OMPL this tree was built against, which
# need not be the system's (OMPL_DIR: the folder of its omplConfig.cmake).
set(ompl_hint "")
if(OMPL_DIR)
  set(ompl_hint "-Dompl_DIR=${OMPL_DIR}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/build"
                        "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix" -DCMAKE_BUILD_TYPE=Release ${ompl_hint}
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "consumer configure failed: ${rc}")
endif()
# ... and found that one, not another on the system (Debian's 1.5 beside an OMPL 2.0 build).
if(OMPL_DIR)
  file(STRINGS "${WORK_DIR}/build/CMakeCache.txt" found REGEX "^ompl_DIR:")
  string(REGEX REPLACE "^ompl_DIR:[A-Z]*=" "" found "${found}")
  file(REAL_PATH "${found}" found_real)
  file(REAL_PATH "${OMPL_DIR}" expected_real)
  if(NOT found_real STREQUAL expected_real)
    message(FATAL_ERROR "the consumer found OMPL in '${found}', not the build's '${OMPL_DIR}'")
  endif()
  message(STATUS "consumer: OMPL from ${found}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/build" RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "consumer build failed: ${rc}")
endif()
execute_process(COMMAND "${WORK_DIR}/build/consumer" RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "consumer run failed: ${rc}")
endif()
execute_process(COMMAND "${WORK_DIR}/build/consumer_ompl" WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "consumer_ompl run failed: ${rc}")
endif()
# The installed tool runs from the prefix alone (its RUNPATH finds our libraries): it builds a
# small grid of the bundled maze and answers a query from it.
set(maze "${SOURCE_DIR}/../../maps/ompl-mazes")
execute_process(COMMAND "${WORK_DIR}/prefix/bin/dmg" cspace --map "${maze}/normal.yaml"
                        --robot "${maze}/../robots/car.yaml" --cell 1 --orientations 4 --no-overlap
                        -o "${WORK_DIR}/installed.dmgc"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "installed dmg cspace failed (${rc}): ${out}${err}")
endif()
file(WRITE "${WORK_DIR}/states.csv" "x,y,theta\n1,1,0\n")
execute_process(COMMAND "${WORK_DIR}/prefix/bin/dmg" query "${WORK_DIR}/installed.dmgc"
                        --states "${WORK_DIR}/states.csv"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc OR NOT out MATCHES "(free|band|collision)")
  message(FATAL_ERROR "installed dmg query failed (${rc}): ${out}${err}")
endif()
