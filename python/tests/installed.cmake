# ctest driver: install the built tree into a scratch prefix, then import the installed module
# from there with only PYTHONPATH set (its RUNPATH must find libdmg in the prefix).
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed: ${rc}")
endif()
set(site "${WORK_DIR}/prefix/${INSTALL_DIR}")
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH "PYTHONPATH=${site}"
          "${PYTHON}" -c "import os, dmg
assert os.path.realpath(dmg.__file__).startswith(os.path.realpath('${site}')), dmg.__file__
r = dmg.load_robot('${MAPS}/robots/car.yaml')
assert r.area > 0
print('installed dmg module:', dmg.__file__)"
  WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed module did not import or run: ${rc}")
endif()
