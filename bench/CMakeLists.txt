# Benchmark executables: plain programs that print tables of timings and ratios.
# Each is also registered with ctest as bench_<name>_smoke: a run of --quick, end to end at
# small sizes. A smoke test fails when the bench cannot run or finds a wrong answer it checks
# (bench_validity: an unsound validity answer; bench_motion: a swept acceptance the sampled
# check refutes). Timings never fail a test, since these machines are shared and noisy.
add_executable(bench_convolution bench_convolution.cpp)
target_compile_options(bench_convolution PRIVATE ${DMG_WARNINGS})
# tests/support: the same random test fields the tests use.
target_include_directories(bench_convolution PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_convolution PRIVATE dmg::dmg Eigen3::Eigen PkgConfig::FFTW3
                                                Threads::Threads nlohmann_json::nlohmann_json)

# Smoke test (registered when the top level enables testing): --quick (64²×10, 128²×10 and
# 256²×20, no 256²×60 and no Gaussian table) takes ~5 s on 2 cores.
add_test(NAME bench_convolution_smoke COMMAND bench_convolution --quick)
set_tests_properties(bench_convolution_smoke PROPERTIES LABELS bench TIMEOUT 120)

# Workspace densities of the paper's two arms: accuracy vs Monte Carlo and time vs the floor.
add_executable(bench_workspace bench_workspace.cpp)
target_compile_options(bench_workspace PRIVATE ${DMG_WARNINGS})
target_include_directories(bench_workspace PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_workspace PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_workspace PRIVATE dmg::dmg Eigen3::Eigen PkgConfig::FFTW3
                                              Threads::Threads nlohmann_json::nlohmann_json)
add_test(NAME bench_workspace_smoke COMMAND bench_workspace --quick)
set_tests_properties(bench_workspace_smoke PROPERTIES LABELS "bench;workspace" TIMEOUT 300)

# C-space grid builds: dmg vs rotate vs their FFT floor, and dmg's accuracy.
add_executable(bench_cspace bench_cspace.cpp)
target_compile_options(bench_cspace PRIVATE ${DMG_WARNINGS})
target_include_directories(bench_cspace PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(bench_cspace PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_cspace PRIVATE dmg::dmg PkgConfig::FFTW3 Threads::Threads nlohmann_json::nlohmann_json)
add_test(NAME bench_cspace_smoke COMMAND bench_cspace --quick)
set_tests_properties(bench_cspace_smoke PROPERTIES LABELS bench TIMEOUT 300)

# Validity checks: the grid-first checker against dmg's FCL check, OMPL.app's mesh check and a
# plain raster SAT check (raster_sat.hpp, ROS maps), per problem and resolution.
add_executable(bench_validity bench_validity.cpp)
target_compile_options(bench_validity PRIVATE ${DMG_WARNINGS})
target_compile_definitions(bench_validity PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# tests/support: the soundness tests' list of problems (maps/ and DMG_SOUNDNESS_PROBLEMS).
target_include_directories(bench_validity PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# yaml-cpp: raster_sat.hpp reads the map's resolution and origin.
target_link_libraries(bench_validity PRIVATE dmg::dmg dmg::ompl nlohmann_json::nlohmann_json yaml-cpp)
# --quick: coarse grids and 2000 states per set; fails on any unsound answer of the grid
# checker, on any grid-invalid answer of its Collision class where FCL says free, and on any
# SAT answer that differs from FCL's farther than 1e-9 m from touching.
add_test(NAME bench_validity_smoke COMMAND bench_validity --quick)
set_tests_properties(bench_validity_smoke PROPERTIES LABELS bench TIMEOUT 300)

# Density-guided IK of the paper's two arms against uniform sampling (include/dmg/arm/arm_ik.hpp).
add_executable(bench_arm_ik bench_arm_ik.cpp)
target_compile_options(bench_arm_ik PRIVATE ${DMG_WARNINGS})
target_include_directories(bench_arm_ik PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(bench_arm_ik PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_arm_ik PRIVATE dmg::dmg Threads::Threads)
add_test(NAME bench_arm_ik_smoke COMMAND bench_arm_ik --quick)
set_tests_properties(bench_arm_ik_smoke PROPERTIES LABELS bench TIMEOUT 300)

# Arm planning among obstacles: DLP and RRTConnect with density / uniform goal sampling.
add_executable(bench_arm_planning bench_arm_planning.cpp)
target_compile_options(bench_arm_planning PRIVATE ${DMG_WARNINGS})
target_compile_definitions(bench_arm_planning PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      DMG_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(bench_arm_planning PRIVATE dmg::ompl CLI11::CLI11)
add_test(NAME bench_arm_planning_smoke COMMAND bench_arm_planning --quick)
set_tests_properties(bench_arm_planning_smoke PROPERTIES LABELS bench TIMEOUT 120)

# Motion checks: the swept check against OMPL's sampled DiscreteMotionValidator on the same
# grid checker and motions (include/dmg/ompl/se2/motion_validation.hpp).
add_executable(bench_motion bench_motion.cpp)
target_compile_options(bench_motion PRIVATE ${DMG_WARNINGS})
target_compile_definitions(bench_motion PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(bench_motion PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_motion PRIVATE dmg::dmg dmg::ompl)
# --quick: side/256 × 36 grids, 1500 motions per set; fails when the swept check accepts a
# motion the sampled check refuses.
add_test(NAME bench_motion_smoke COMMAND bench_motion --quick)
set_tests_properties(bench_motion_smoke PROPERTIES LABELS bench TIMEOUT 300)

# The union and its load-time check on large generated inputs (normalize(), checkUnion()).
add_executable(bench_union bench_union.cpp)
target_compile_options(bench_union PRIVATE ${DMG_WARNINGS})
target_include_directories(bench_union PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_union PRIVATE dmg::dmg)
add_test(NAME bench_union_smoke COMMAND bench_union --quick)  # fails on a wrong union area
set_tests_properties(bench_union_smoke PROPERTIES LABELS bench TIMEOUT 120)

# The C-space grid update against a full rebuild on the warehouse's planning grid; every update
# is compared byte for byte with a rebuild (include/dmg/cspace/grid_update.hpp).
add_executable(bench_grid_update bench_grid_update.cpp)
target_compile_options(bench_grid_update PRIVATE ${DMG_WARNINGS})
target_compile_definitions(bench_grid_update PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_grid_update PRIVATE dmg::dmg Threads::Threads)
# --quick: side/256 × 36, a 1 m box; fails when an update differs from the rebuild.
add_test(NAME bench_grid_update_smoke COMMAND bench_grid_update --quick)
set_tests_properties(bench_grid_update_smoke PROPERTIES LABELS bench TIMEOUT 300)

# A live map's query cost: the checker over a fixed scene against the same over a LiveGrid.
add_executable(bench_live_checker bench_live_checker.cpp)
target_compile_options(bench_live_checker PRIVATE ${DMG_WARNINGS})
target_compile_definitions(bench_live_checker PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_live_checker PRIVATE dmg::ompl Threads::Threads)
add_test(NAME bench_live_checker_smoke COMMAND bench_live_checker --quick)
set_tests_properties(bench_live_checker_smoke PROPERTIES LABELS bench TIMEOUT 300)

# First touch of a large buffer in 4 KiB pages against LargeBufferAllocator's huge pages.
add_executable(bench_first_touch bench_first_touch.cpp)
target_compile_options(bench_first_touch PRIVATE ${DMG_WARNINGS})
target_link_libraries(bench_first_touch PRIVATE dmg::dmg)
add_test(NAME bench_first_touch_smoke COMMAND bench_first_touch --quick)
set_tests_properties(bench_first_touch_smoke PROPERTIES LABELS bench TIMEOUT 120)

# planPicture on the maze and WorldCanvas::fill against the former whole-frame fill; fails when
# the two pictures differ by a byte.
add_executable(bench_plan_picture bench_plan_picture.cpp)
target_compile_options(bench_plan_picture PRIVATE ${DMG_WARNINGS})
target_compile_definitions(bench_plan_picture PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_plan_picture PRIVATE dmg::dmg)
target_include_directories(bench_plan_picture PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_test(NAME bench_plan_picture_smoke COMMAND bench_plan_picture --quick)
set_tests_properties(bench_plan_picture_smoke PROPERTIES LABELS bench TIMEOUT 120)
