find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per unit, each discovered by ctest; the sources sit in one folder per layer,
# like src/ and include/dmg/. Tests may use the private headers of src/.
#   dmg_add_test(<layer>/<test_name> [OMPL] [CLI] [LIBS lib...])
#     OMPL  links dmg::ompl (the OMPL/FCL layer);
#     CLI   runs the `dmg` executable (tests/support/cli_run.hpp: DMG_CLI, JSON output);
#     LIBS  further libraries the test checks against (Boost.Geometry, libpng).
function(dmg_add_test path)
  cmake_parse_arguments(PARSE_ARGV 1 arg "OMPL;CLI" "" "LIBS")
  get_filename_component(name ${path} NAME)
  add_executable(${name} ${path}.cpp)
  target_compile_options(${name} PRIVATE ${DMG_WARNINGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE dmg::dmg GTest::gtest GTest::gtest_main Threads::Threads
                                        ${arg_LIBS})
  target_compile_definitions(${name} PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DMG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(arg_OMPL)
    target_link_libraries(${name} PRIVATE dmg::ompl)
  endif()
  if(arg_CLI)
    add_dependencies(${name} dmg_cli)
    target_compile_definitions(${name} PRIVATE DMG_CLI="$<TARGET_FILE:dmg_cli>")
    target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
  endif()
  # ::testing::TempDir() is this build's test_tmp, not /tmp: the tests name their folders after
  # the test, so two suites on one machine (CI beside a developer's build, Debug beside
  # Release) would otherwise write into each other's files.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 ENVIRONMENT "TEST_TMPDIR=${DMG_TEST_TMPDIR}")
endfunction()
set(DMG_TEST_TMPDIR ${PROJECT_BINARY_DIR}/test_tmp)
file(MAKE_DIRECTORY ${DMG_TEST_TMPDIR})

# The installed package works for another CMake project (find_package(dmg), dmg::dmg and
# dmg::ompl); the consumer is pointed at the OMPL this build used (scripts/check-ompl.sh).
add_test(NAME consumer_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DOMPL_DIR=${ompl_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-test -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 300)

# The layers: every include points down the order of README's "Layers" section.
add_test(NAME layers_include_only_down
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)

# core
dmg_add_test(core/test_grid)
dmg_add_test(core/test_progress)
dmg_add_test(core/test_hash)
dmg_add_test(core/test_number_list)  # the one parser of comma-separated number lists

# transform: against the direct sums of the paper's integrals and the ansatz
dmg_add_test(transform/test_fourier)
dmg_add_test(transform/test_fourier_vs_direct)
dmg_add_test(transform/test_paper_ansatz)
dmg_add_test(transform/test_direct)
dmg_add_test(transform/test_ansatz)
dmg_add_test(transform/test_convolution)
dmg_add_test(transform/test_fft)

# geometry (checked against Boost.Geometry directly: the library keeps it private)
dmg_add_test(geometry/test_geometry LIBS Boost::headers)
dmg_add_test(geometry/test_rasterize LIBS Boost::headers)
dmg_add_test(geometry/test_rasterize_rows)  # rows of the raster, bit for bit (the grid update)
dmg_add_test(geometry/test_union OMPL)
dmg_add_test(geometry/test_union_scale)  # 1e5-vertex and 1e5-triangle inputs

# io
dmg_add_test(io/test_npy)
dmg_add_test(io/test_png)
dmg_add_test(io/test_plan_pictures)
dmg_add_test(io/test_world_image)  # WorldCanvas::fill: byte-identical to the whole-frame fill
dmg_add_test(io/test_ros_map LIBS PNG::PNG)  # writes RGBA PNGs
dmg_add_test(io/test_raster_bounds)
dmg_add_test(io/test_world)
dmg_add_test(io/test_problem)
dmg_add_test(io/test_map_problem)
dmg_add_test(io/test_arm_file)
dmg_add_test(io/test_workspace_files)
# θ + 2πk read as one wrapped angle by every reader (states files, problem files).
dmg_add_test(io/test_angle_wrap)
dmg_add_test(io/test_states_file)  # states files: the number-list parser's messages
# Hostile inputs (tests/data/hostile): clear errors, never a crash, hang or wrong answer.
dmg_add_test(io/test_hostile_inputs CLI)
# COLLADA scene graphs: <instance_node> cycles, references to nothing, exponential fan-outs.
dmg_add_test(io/test_collada_instances)
dmg_add_test(io/test_output_rule CLI)  # the one rule for every file dmg writes
dmg_add_test(io/test_output_rule_concurrency)  # N writers of one path: the lock, the claims, the last rename
dmg_add_test(io/test_input_files)  # the one rule for every file dmg reads

# arm
dmg_add_test(arm/test_arm)
dmg_add_test(arm/test_segment_density)
dmg_add_test(arm/test_convolved_density)
dmg_add_test(arm/test_arm_ik)
dmg_add_test(arm/test_arm_split)
dmg_add_test(arm/test_arm_workspace)
dmg_add_test(arm/test_ik_search)

# scene: worlds and robots from memory, on the file readers' path (same worlds, same errors)
dmg_add_test(scene/test_occupancy_grid)
dmg_add_test(scene/test_shapes)

# cspace
dmg_add_test(cspace/test_cspace)
dmg_add_test(cspace/test_cspace_file)
dmg_add_test(cspace/test_nearest_orientation)  # θ → slice: lookups and dmg render agree
dmg_add_test(io/test_cspace_export)
# builds of a few hundred MB in forked children: the estimate against the measured peak
dmg_add_test(cspace/test_cspace_memory)
dmg_add_test(cspace/test_grid_update)  # the update against a rebuild, byte for byte

# ompl/se2: FCL, validity from the grid, motion validation, planning
dmg_add_test(ompl/se2/test_fcl_world OMPL)
dmg_add_test(ompl/se2/test_mesh_checker OMPL)
dmg_add_test(ompl/se2/test_fcl_validity_checker OMPL)
dmg_add_test(ompl/se2/test_motion_validation OMPL)
dmg_add_test(ompl/se2/test_ompl_planning OMPL)
dmg_add_test(ompl/se2/test_new_planners OMPL)  # OMPL 2.0's AORRTC and BLIT*: offered on 2.0, refused before
dmg_add_test(ompl/se2/test_grid_soundness OMPL)
dmg_add_test(ompl/se2/test_band_check OMPL)
dmg_add_test(ompl/se2/test_swept_motion OMPL)
dmg_add_test(ompl/se2/test_soundness_raw OMPL)
dmg_add_test(ompl/se2/test_path_soundness_raw OMPL)
dmg_add_test(ompl/se2/test_grid_validity_checker OMPL CLI)
dmg_add_test(ompl/se2/test_live_grid OMPL)

# ompl/arm
dmg_add_test(ompl/arm/test_arm_planning OMPL)
dmg_add_test(ompl/arm/test_arm_motion OMPL)
dmg_add_test(ompl/arm/test_arm_grid_checker OMPL)
dmg_add_test(ompl/arm/test_arm_fold OMPL)
dmg_add_test(ompl/arm/test_arm_sweep OMPL)
# Continuous joint angles for revolute arms (and `dmg plan-arm --continuous`).
dmg_add_test(ompl/arm/test_joint_angle_state_space OMPL CLI)

# bench: the benchmarks' raster SAT baseline (bench/raster_sat.hpp) is a correct check
dmg_add_test(bench/test_raster_sat OMPL LIBS yaml-cpp)
target_include_directories(test_raster_sat PRIVATE ${PROJECT_SOURCE_DIR})

# Shared checkers and samplers from 8 threads (scripts/check-tsan.sh runs it under TSan).
dmg_add_test(ompl/test_thread_safety OMPL)

# cli: the `dmg` executable end to end
dmg_add_test(cli/test_cli CLI)
dmg_add_test(cli/test_cspace_cli CLI)
dmg_add_test(cli/test_update_cli CLI)
dmg_add_test(cli/test_workspace_cli CLI)
dmg_add_test(cli/test_ik_cli CLI)
dmg_add_test(cli/test_bench_cli CLI)
dmg_add_test(cli/test_plan_arm_cli CLI)
# θ + 2πk: one answer from check, query, plan, ik and plan-arm; NaN and ±inf named
dmg_add_test(cli/test_angle_cli CLI)
dmg_add_test(cli/test_hostile_cli CLI)
