# A separate project that consumes an installed dmg through find_package: proves the exported
# package config works.
cmake_minimum_required(VERSION 3.25)
project(dmg_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(dmg 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dmg::dmg)
# dmg::ompl brings OMPL with it: an OMPL program gets the grid checker's type.
add_executable(consumer_ompl main_ompl.cpp)
target_link_libraries(consumer_ompl PRIVATE dmg::ompl)
