# libFuzzer harnesses of the file readers, one per format (scripts/check-hostile.sh builds
# and runs them). The harnesses must link a dmg library built with the same sanitizers and
# with libFuzzer's coverage instrumentation, or the fuzzer would be blind inside the readers:
# so the flags come in through CMAKE_CXX_FLAGS for the whole build, and are checked here.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DMG_BUILD_FUZZ needs clang (libFuzzer ships with it), got "
                      "${CMAKE_CXX_COMPILER_ID}: configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "(scripts/check-hostile.sh does)")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*fuzzer-no-link")
  message(FATAL_ERROR "DMG_BUILD_FUZZ: CMAKE_CXX_FLAGS must contain -fsanitize=...,fuzzer-no-link "
                      "(e.g. -fsanitize=address,undefined,fuzzer-no-link) so that the library is "
                      "instrumented like the harnesses; got '${CMAKE_CXX_FLAGS}'. "
                      "scripts/check-hostile.sh sets them.")
endif()

find_package(ZLIB REQUIRED)  # PNG chunk CRCs (fuzz_map_image) and the big PNGs of image_seeds.hpp

set(DMG_FUZZERS fuzz_npy fuzz_dmgc fuzz_dmgt fuzz_ros_map fuzz_map_image fuzz_polygon_world
                fuzz_robot fuzz_arm fuzz_problem fuzz_collada fuzz_output_rule)
foreach(name ${DMG_FUZZERS})
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${DMG_WARNINGS})
  # Private headers: the checksum (hash.hpp) and the tail cache are not public API.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE dmg::dmg ZLIB::ZLIB)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()

# The binary seeds (npy, dmgc, dmgt, images), written by the library's own writers.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_compile_options(fuzz_make_seeds PRIVATE ${DMG_WARNINGS})
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fuzz_make_seeds PRIVATE dmg::dmg ZLIB::ZLIB)
add_custom_target(dmg_fuzzers DEPENDS ${DMG_FUZZERS} fuzz_make_seeds)
