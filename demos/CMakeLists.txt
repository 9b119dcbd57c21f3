add_executable(dmg_convolve_demo convolve_densities.cpp)
target_compile_options(dmg_convolve_demo PRIVATE ${DMG_WARNINGS})
target_link_libraries(dmg_convolve_demo PRIVATE dmg::dmg CLI11::CLI11)
target_compile_definitions(dmg_convolve_demo PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The main demo (README's first command): planning with the grid-first validity checker.
add_executable(dmg_plan_demo plan_problem.cpp)
target_compile_options(dmg_plan_demo PRIVATE ${DMG_WARNINGS})
target_link_libraries(dmg_plan_demo PRIVATE dmg::ompl CLI11::CLI11)
target_compile_definitions(dmg_plan_demo PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Arm demo: a discretely actuated arm planned round an obstacle, its motion drawn.
add_executable(dmg_plan_arm_demo plan_arm.cpp)
target_compile_options(dmg_plan_arm_demo PRIVATE ${DMG_WARNINGS})
target_link_libraries(dmg_plan_arm_demo PRIVATE dmg::ompl CLI11::CLI11)
target_compile_definitions(dmg_plan_arm_demo PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Replanning while the map changes: a pallet dropped on the path, the grid updated, a new plan.
add_executable(dmg_replan_demo replan_live.cpp)
target_compile_options(dmg_replan_demo PRIVATE ${DMG_WARNINGS})
target_link_libraries(dmg_replan_demo PRIVATE dmg::ompl CLI11::CLI11)
target_compile_definitions(dmg_replan_demo PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(DMG_BUILD_TESTS)  # the demo runs end to end (it exits non-zero when a replan fails)
  add_test(NAME ReplanDemo.ThreeEditsThreeReplans
           COMMAND dmg_replan_demo --moves 3 --runtime 10 --out ${CMAKE_CURRENT_BINARY_DIR}/replan-smoke)
endif()
