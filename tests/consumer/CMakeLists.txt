# A separate project that consumes an installed dmg through find_package: proves the exported
# package config works.
cmake_minimum_required(VERSION 3.25)
project(dmg_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(dmg 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dmg::dmg)
