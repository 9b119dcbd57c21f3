find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per unit, each discovered by ctest. Tests may use private headers in src/.
function(dmg_add_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_compile_options(${name} PRIVATE ${DMG_WARNINGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE dmg::dmg GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(${name} PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DMG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# The installed package works for another CMake project (find_package(dmg), dmg::dmg).
add_test(NAME consumer_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-test -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer_find_package PROPERTIES TIMEOUT 300)

# Core
dmg_add_test(test_grid)
dmg_add_test(test_npy)
dmg_add_test(test_png)
dmg_add_test(test_progress)

# The transform
dmg_add_test(test_fourier)
dmg_add_test(test_fourier_vs_direct)
dmg_add_test(test_paper_ansatz)

# Transform references
dmg_add_test(test_direct)
dmg_add_test(test_ansatz)

# Arms
dmg_add_test(test_arm)
dmg_add_test(test_workspace)
dmg_add_test(test_arm_density)
dmg_add_test(test_workspace_cli)
add_dependencies(test_workspace_cli dmg_cli)
target_compile_definitions(test_workspace_cli PRIVATE DMG_CLI="$<TARGET_FILE:dmg_cli>")
target_link_libraries(test_workspace_cli PRIVATE nlohmann_json::nlohmann_json)

# Worlds and problems
dmg_add_test(test_ros_map)
target_link_libraries(test_ros_map PRIVATE PNG::PNG)  # writes RGBA PNGs
dmg_add_test(test_world)
dmg_add_test(test_problem)

# Geometry
dmg_add_test(test_geometry)
dmg_add_test(test_rasterize)
# The tests check against Boost.Geometry directly (the library keeps it private).
target_link_libraries(test_geometry PRIVATE Boost::headers)
target_link_libraries(test_rasterize PRIVATE Boost::headers)

# Configuration-space obstacles
dmg_add_test(test_cspace)
dmg_add_test(test_cspace_file)
dmg_add_test(test_cspace_cli)
add_dependencies(test_cspace_cli dmg_cli)
target_compile_definitions(test_cspace_cli PRIVATE DMG_CLI="$<TARGET_FILE:dmg_cli>")
target_link_libraries(test_cspace_cli PRIVATE nlohmann_json::nlohmann_json)

# Hostile inputs (tests/data/hostile): clear errors, never a crash, hang or wrong answer.
dmg_add_test(test_hostile_inputs)
add_dependencies(test_hostile_inputs dmg_cli)
target_compile_definitions(test_hostile_inputs PRIVATE DMG_CLI="$<TARGET_FILE:dmg_cli>")

# Command line
dmg_add_test(test_cli)
add_dependencies(test_cli dmg_cli)
target_compile_definitions(test_cli PRIVATE DMG_CLI="$<TARGET_FILE:dmg_cli>")
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)

# OMPL integration
foreach(name test_fcl_world test_fcl_validity_checker test_motion_validation test_ompl_planning
             test_union)
  dmg_add_test(${name})
  target_link_libraries(${name} PRIVATE dmg::ompl)
endforeach()

# Validity from the grid
foreach(name test_grid_soundness test_soundness_raw test_grid_validity_checker)
  dmg_add_test(${name})
  target_link_libraries(${name} PRIVATE dmg::ompl)
endforeach()
add_dependencies(test_grid_validity_checker dmg_cli)
target_compile_definitions(test_grid_validity_checker PRIVATE DMG_CLI="$<TARGET_FILE:dmg_cli>")
target_link_libraries(test_grid_validity_checker PRIVATE nlohmann_json::nlohmann_json)

# Arm inverse kinematics
dmg_add_test(test_arm_ik)
dmg_add_test(test_ik_cli)
add_dependencies(test_ik_cli dmg_cli)
target_compile_definitions(test_ik_cli PRIVATE DMG_CLI="$<TARGET_FILE:dmg_cli>")
target_link_libraries(test_ik_cli PRIVATE nlohmann_json::nlohmann_json)

# Benchmarks
dmg_add_test(test_bench_cli)
add_dependencies(test_bench_cli dmg_cli)
target_compile_definitions(test_bench_cli PRIVATE DMG_CLI="$<TARGET_FILE:dmg_cli>")
target_link_libraries(test_bench_cli PRIVATE nlohmann_json::nlohmann_json)

# Arm planning
dmg_add_test(test_arm_planning)
target_link_libraries(test_arm_planning PRIVATE dmg::ompl)
dmg_add_test(test_arm_motion)
target_link_libraries(test_arm_motion PRIVATE dmg::ompl)
dmg_add_test(test_arm_grid_checker)
target_link_libraries(test_arm_grid_checker PRIVATE dmg::ompl)
dmg_add_test(test_arm_fold)
target_link_libraries(test_arm_fold PRIVATE dmg::ompl)
dmg_add_test(test_plan_arm_cli)
add_dependencies(test_plan_arm_cli dmg_cli)
target_compile_definitions(test_plan_arm_cli PRIVATE DMG_CLI="$<TARGET_FILE:dmg_cli>")
target_link_libraries(test_plan_arm_cli PRIVATE nlohmann_json::nlohmann_json)
# Continuous joint angles for revolute arms (and `dmg plan-arm --continuous`).
dmg_add_test(test_arm_joint_space)
add_dependencies(test_arm_joint_space dmg_cli)
target_compile_definitions(test_arm_joint_space PRIVATE DMG_CLI="$<TARGET_FILE:dmg_cli>")
target_link_libraries(test_arm_joint_space PRIVATE dmg::ompl nlohmann_json::nlohmann_json)
# Shared checkers and samplers from 8 threads (scripts/check-tsan.sh runs it under TSan).
dmg_add_test(test_thread_safety)
target_link_libraries(test_thread_safety PRIVATE dmg::ompl)
