cmake_minimum_required(VERSION 3.25)
project(dmg VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Fourier transform on the discrete motion group for OMPL planning")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DMG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DMG_BUILD_BENCH "Build the benchmark executables" ON)
option(DMG_BUILD_DEMOS "Build the demos" ON)
option(DMG_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)
option(DMG_BUILD_PYTHON "Build the Python module dmg when pybind11, Python 3 and NumPy are found (python/)" ON)
option(DMG_BUILD_FUZZ "Build the libFuzzer harnesses of the file readers (clang; scripts/check-hostile.sh)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3 fftw3f)
find_package(PNG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.74 REQUIRED)          # header-only: Boost.Geometry
find_package(assimp REQUIRED)              # COLLADA meshes (OMPL.app problems)
find_package(pugixml REQUIRED)             # COLLADA checked as XML before Assimp reads it
# Clipper 6 (libpolyclipping-dev): the exact integer union of world polygons (geometry.hpp).
# Included as <polyclipping/clipper.hpp>; only the library is needed here.
find_library(DMG_POLYCLIPPING_LIBRARY NAMES polyclipping REQUIRED)
find_package(fcl 0.7 REQUIRED)             # exact collision checks (dmg_ompl)
find_package(ompl REQUIRED)                # OMPL 1.5: OMPL_INCLUDE_DIRS, OMPL_LIBRARIES

set(DMG_WARNINGS -Wall -Wextra -Wpedantic)
if(DMG_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -g -O1)
  add_link_options(-fsanitize=thread)
endif()

# ---- the library: one target, dmg::dmg --------------------------------------------------
add_library(dmg SHARED)
add_library(dmg::dmg ALIAS dmg)
set_target_properties(dmg PROPERTIES EXPORT_NAME dmg VERSION ${PROJECT_VERSION} SOVERSION 0)
target_compile_options(dmg PRIVATE ${DMG_WARNINGS})
target_include_directories(dmg
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
# No FFTW, Eigen or libpng type appears in a public header: they stay private.
target_link_libraries(dmg PRIVATE PkgConfig::FFTW3 Eigen3::Eigen PNG::PNG yaml-cpp Threads::Threads
                                  Boost::headers assimp::assimp pugixml::pugixml
                                  ${DMG_POLYCLIPPING_LIBRARY})

# One folder per layer, in src/<layer>/ and include/dmg/<layer>/; a layer includes only the
# layers below it (README, "Layers").
# core: grids, fields, SE(2) and angles, progress.
target_sources(dmg PRIVATE
  src/core/grid.cpp
  src/core/se2.cpp
  src/core/number_list.cpp
  src/core/detail/input_file.cpp
  src/core/detail/output_file.cpp
  src/core/progress.cpp)
# transform: the Fourier transform on the discrete motion group and its reference sums.
target_sources(dmg PRIVATE
  src/transform/fft.cpp
  src/transform/fourier.cpp
  src/transform/ring_grid.cpp
  src/transform/large_buffer.cpp
  src/transform/direct.cpp
  src/transform/ansatz.cpp
  src/transform/convolution.cpp)
# geometry: polygons, their union, margins, area-coverage rasterization.
target_sources(dmg PRIVATE
  src/geometry/geometry.cpp
  src/geometry/polygon_union.cpp
  src/geometry/union_check.cpp
  src/geometry/rasterize.cpp
  src/geometry/extrude.cpp
  src/geometry/planar_collision.cpp
  src/geometry/detail/obstacle_index.cpp)
# arm: discretely actuated arms, workspace densities, inverse kinematics, the tail cache,
# the link bodies.
target_sources(dmg PRIVATE
  src/arm/arm.cpp
  src/arm/arm_split.cpp
  src/arm/arm_workspace.cpp
  src/arm/ik_search.cpp
  src/arm/segment_density.cpp
  src/arm/convolved_density.cpp
  src/arm/arm_ik.cpp
  src/arm/tail_cache.cpp
  src/arm/arm_body.cpp)
# scene: worlds, robots and problems as the grid, the checkers and the planners take them.
target_sources(dmg PRIVATE
  src/scene/world.cpp
  src/scene/occupancy_grid.cpp src/scene/shapes.cpp src/scene/footprint.cpp)
# cspace: configuration-space obstacles, the SE(2) overlap grid and its file.
target_sources(dmg PRIVATE
  src/cspace/cspace_grid.cpp
  src/cspace/cspace_build.cpp
  src/cspace/cspace_file.cpp
  src/cspace/grid_update.cpp)
# io: the adapter at the edge, beside the CLI: every user-facing reader and writer (npy, PNG,
# ROS maps, polygon worlds, robots, arms, COLLADA, OMPL.app .cfg; C-space, plan and arm
# pictures, states CSV).
target_sources(dmg PRIVATE
  src/io/npy.cpp
  src/io/png_image.cpp
  src/io/world.cpp
  src/io/world_image.cpp
  src/io/map_image.cpp
  src/io/ros_map.cpp
  src/io/polygon_world.cpp
  src/io/robot_file.cpp
  src/io/arm_file.cpp
  src/io/states_file.cpp
  src/io/field_image.cpp
  src/io/workspace_files.cpp
  src/io/collada_mesh.cpp
  src/io/collada_check.cpp
  src/io/problem_file.cpp
  src/io/map_problem.cpp
  src/io/cspace_export.cpp
  src/io/plan_pictures.cpp
  src/io/arm_picture.cpp
  src/io/omplapp_meshes.cpp)

# ---- dmg::ompl: what OMPL programs plug in (validity checker, samplers, FCL) ---------------
# A second library so that users of the core need neither OMPL nor FCL.
add_library(dmg_ompl SHARED)
add_library(dmg::ompl ALIAS dmg_ompl)
set_target_properties(dmg_ompl PROPERTIES EXPORT_NAME ompl VERSION ${PROJECT_VERSION} SOVERSION 0)
target_compile_options(dmg_ompl PRIVATE ${DMG_WARNINGS})
target_include_directories(dmg_ompl
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
# OMPL is public (its types are in our headers). Built here, dmg::ompl uses what find_package
# found; installed, it names dmg::OMPL, a target the package config makes from the OMPL that
# the consumer's find_dependency(ompl) finds: an imported ompl::ompl (OMPL >= 1.7) or the
# OMPL_INCLUDE_DIRS / OMPL_LIBRARIES variables (1.5). No OMPL path is frozen into the package.
target_link_libraries(dmg_ompl
  PUBLIC dmg::dmg "$<BUILD_INTERFACE:${OMPL_LIBRARIES}>" $<INSTALL_INTERFACE:dmg::OMPL>
  PRIVATE fcl Boost::headers Threads::Threads)
# ompl/se2: rigid bodies in SE(2): FCL worlds, the grid validity checker, motion
# validation, state spaces, planning contexts and benchmarks.
target_sources(dmg_ompl PRIVATE
  src/ompl/se2/fcl_world.cpp
  src/ompl/se2/fcl_validity_checker.cpp
  src/ompl/se2/mesh_checker.cpp
  src/ompl/se2/state_spaces.cpp
  src/ompl/se2/motion_validation.cpp
  src/ompl/se2/grid_scene.cpp
  src/ompl/se2/grid_validity_checker.cpp
  src/ompl/se2/published_scene.cpp
  src/ompl/se2/live_grid.cpp
  src/ompl/se2/planning.cpp
  src/ompl/se2/benchmark.cpp
  src/ompl/se2/checker_comparison.cpp)
# ompl/arm: discretely actuated arms: state spaces, link validity, density-guided goal
# regions and samplers, the arm planning context, and the density lattice planner.
target_sources(dmg_ompl PRIVATE
  src/ompl/arm/lattice_state_space.cpp
  src/ompl/arm/arm_validity_checker.cpp
  src/ompl/arm/arm_motion_validator.cpp
  src/ompl/arm/arm_sampling.cpp
  src/ompl/arm/arm_planning.cpp
  src/ompl/arm/joint_angle_state_space.cpp
  src/ompl/arm/density_lattice_planner.cpp)
# OMPL's headers are not -Wextra -Wpedantic clean: include them as system headers, here and
# in every target that links dmg::ompl.
target_include_directories(dmg_ompl SYSTEM PUBLIC "$<BUILD_INTERFACE:${OMPL_INCLUDE_DIRS}>")

# ---- the command-line tool ----------------------------------------------------------------
add_executable(dmg_cli src/cli/main.cpp src/cli/convolve_command.cpp src/cli/workspace_command.cpp
               src/cli/cspace_command.cpp src/cli/plan_command.cpp
               src/cli/bench_command.cpp src/cli/ik_command.cpp
               src/cli/plan_arm_command.cpp src/cli/update_command.cpp)
set_target_properties(dmg_cli PROPERTIES OUTPUT_NAME dmg)
target_compile_options(dmg_cli PRIVATE ${DMG_WARNINGS})
target_include_directories(dmg_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
# Options and printing only: what the commands do is the library's.
target_link_libraries(dmg_cli PRIVATE dmg::dmg dmg::ompl CLI11::CLI11 nlohmann_json::nlohmann_json)

# Before the subdirectories: bench/ registers its --quick smoke tests with ctest too.
if(DMG_BUILD_TESTS)
  enable_testing()
endif()
if(DMG_BUILD_DEMOS)
  add_subdirectory(demos)
endif()
if(DMG_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DMG_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(DMG_BUILD_PYTHON)
  add_subdirectory(python)  # says why when it builds nothing
endif()
if(DMG_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install and package config -----------------------------------------------------------
# Installed, the libraries find the dependencies they were linked against outside the system
# folders (an OMPL in /opt/ompl-1.7.0 or a ROS prefix) without LD_LIBRARY_PATH: a consumer's
# own RUNPATH does not apply to the dependencies of the libraries it loads.
set_target_properties(dmg dmg_ompl dmg_cli PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
# ... and the installed `dmg` finds our own libraries wherever the prefix is moved: relative
# RUNPATHs, since `cmake --install --prefix P` chooses P after the build.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(dmg_installed_libdir "${CMAKE_INSTALL_LIBDIR}")
else()
  set(dmg_installed_libdir "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
set_target_properties(dmg_cli PROPERTIES INSTALL_RPATH "${dmg_installed_libdir}")
set_target_properties(dmg dmg_ompl PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS dmg dmg_ompl dmg_cli EXPORT dmgTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/dmg DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT dmgTargets NAMESPACE dmg:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dmg)
configure_package_config_file(cmake/dmgConfig.cmake.in
  ${PROJECT_BINARY_DIR}/dmgConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dmg)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dmgConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dmgConfig.cmake ${PROJECT_BINARY_DIR}/dmgConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dmg)
