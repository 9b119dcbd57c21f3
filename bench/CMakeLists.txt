# Benchmark executables: plain programs that print tables of timings and ratios.
add_executable(bench_convolution bench_convolution.cpp)
target_compile_options(bench_convolution PRIVATE ${DMG_WARNINGS})
# tests/support: the same random test fields the tests use.
target_include_directories(bench_convolution PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_convolution PRIVATE dmg::dmg Eigen3::Eigen PkgConfig::FFTW3
                                                Threads::Threads nlohmann_json::nlohmann_json)

# Smoke test (registered when the top level enables testing): --quick takes ~15 s on 2 cores.
add_test(NAME bench_convolution_quick COMMAND bench_convolution --quick)
set_tests_properties(bench_convolution_quick PROPERTIES LABELS bench TIMEOUT 120)

# Workspace densities of the paper's two arms: accuracy vs Monte Carlo and time vs the floor.
add_executable(bench_workspace bench_workspace.cpp)
target_compile_options(bench_workspace PRIVATE ${DMG_WARNINGS})
target_include_directories(bench_workspace PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_workspace PRIVATE DMG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_workspace PRIVATE dmg::dmg Eigen3::Eigen PkgConfig::FFTW3
                                              Threads::Threads nlohmann_json::nlohmann_json)
add_test(NAME bench_workspace_quick COMMAND bench_workspace --quick)
set_tests_properties(bench_workspace_quick PROPERTIES LABELS "bench;workspace" TIMEOUT 300)
