# The Python module `dmg` (pybind11): scenes, grids and batched checks as NumPy arrays
# (docs/python.md). One extension module, built into ${PROJECT_BINARY_DIR}/python so that
# `PYTHONPATH=<build>/python python3 -c 'import dmg'` works, installed into the prefix's
# site-packages by `cmake --install`.

# A ThreadSanitizer build's module would not load into an uninstrumented python3 (the TSan
# runtime must come first), and its tests would fail for that alone.
if(DMG_SANITIZE_THREAD)
  message(STATUS "dmg Python module: not built with DMG_SANITIZE_THREAD")
  set(DMG_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()

# The interpreter: Python3_EXECUTABLE when given; otherwise the first of `python3` on PATH and
# /usr/bin/python3 (Debian's, where python3-numpy installs) that imports NumPy. FindPython
# alone takes the first python3 on PATH and gives up when that one lacks NumPy (a pyenv shim,
# say), although the system's has it.
if(NOT Python3_EXECUTABLE)
  find_program(dmg_path_python3 NAMES python3 NO_CACHE)
  foreach(candidate IN ITEMS "${dmg_path_python3}" /usr/bin/python3)
    if(candidate AND EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE numpy_missing
                      OUTPUT_QUIET ERROR_QUIET)
      if(NOT numpy_missing)
        set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "Python interpreter of the dmg module")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG)  # after Python3: pybind11 then uses FindPython's result
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "dmg Python module: not built (needs Python 3 with its headers and NumPy, and "
                 "pybind11: apt-get install pybind11-dev python3-dev python3-numpy, or "
                 "scripts/install-deps.sh; -DPython3_EXECUTABLE=... picks the interpreter)")
  set(DMG_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()
message(STATUS "dmg Python module: for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")
set(DMG_PYTHON_BUILT ON PARENT_SCOPE)

pybind11_add_module(dmg_python MODULE
  src/module.cpp src/scene_bindings.cpp src/grid_bindings.cpp src/check_bindings.cpp)
target_sources(dmg_python PRIVATE src/plan_bindings.cpp)
target_sources(dmg_python PRIVATE src/live_bindings.cpp)
target_sources(dmg_python PRIVATE src/arm_bindings.cpp)
set_target_properties(dmg_python PROPERTIES OUTPUT_NAME dmg
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_compile_options(dmg_python PRIVATE ${DMG_WARNINGS})
# src/: core/detail/parallel.hpp, the library's thread split (private, as for the CLI).
target_include_directories(dmg_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(dmg_python PRIVATE dmg::dmg dmg::ompl)

# Installed into a site-packages folder relative to CMAKE_INSTALL_PREFIX: the interpreter's
# own search-path entry under that prefix when it has one (Debian's python3 searches
# /usr/local/lib/python3.X/dist-packages and /usr/lib/python3/dist-packages, so the default
# prefix and /usr need no PYTHONPATH), else its Python3_SITEARCH taken relative to its own
# prefix (lib/python3/dist-packages for Debian's; PYTHONPATH=<prefix>/that then). The module
# finds libdmg in the prefix's libdir by a relative RUNPATH, so the prefix may move.
execute_process(
  COMMAND "${Python3_EXECUTABLE}" -c "import os, sys
prefix = os.path.realpath(sys.argv[1])
for p in sys.path:
    rel = os.path.relpath(os.path.realpath(p), prefix)
    if p.endswith(('site-packages', 'dist-packages')) and rel.startswith('lib'):
        print(rel); break
else:
    print(os.path.relpath(sys.argv[2], sys.prefix))" "${CMAKE_INSTALL_PREFIX}" "${Python3_SITEARCH}"
  OUTPUT_VARIABLE dmg_site_relative OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT dmg_site_relative OR dmg_site_relative MATCHES "^\\.\\.")  # outside: a plain default
  set(dmg_site_relative "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
endif()
set(DMG_PYTHON_INSTALL_DIR "${dmg_site_relative}" CACHE STRING
    "Where cmake --install puts the dmg module, relative to CMAKE_INSTALL_PREFIX")
file(RELATIVE_PATH dmg_site_to_lib "/prefix/${DMG_PYTHON_INSTALL_DIR}" "/prefix/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(dmg_python PROPERTIES INSTALL_RPATH "$ORIGIN/${dmg_site_to_lib}"
                      INSTALL_RPATH_USE_LINK_PATH TRUE)
install(TARGETS dmg_python LIBRARY DESTINATION ${DMG_PYTHON_INSTALL_DIR})

if(DMG_BUILD_TESTS)
  # pytest exits 5 when it collects nothing, and ctest fails a test on any non-zero exit:
  # so no pass regex here (one would make ctest ignore the exit code).
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DMG_MAPS=${PROJECT_SOURCE_DIR}/maps"
    TIMEOUT 300)
  add_test(NAME python_installed
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${PROJECT_BINARY_DIR}/python-install-test
                   -DINSTALL_DIR=${DMG_PYTHON_INSTALL_DIR} -DPYTHON=${Python3_EXECUTABLE}
                   -DMAPS=${PROJECT_SOURCE_DIR}/maps -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/installed.cmake)
  set_tests_properties(python_installed PROPERTIES TIMEOUT 120)
endif()
