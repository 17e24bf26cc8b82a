# An outside project that uses an installed swarmplan:
#   cmake --install <swarmplan build> --prefix /opt/swarmplan
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=/opt/swarmplan && cmake --build build-embed
cmake_minimum_required(VERSION 3.22)
project(embed_swarmplan LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(swarmplan CONFIG REQUIRED)
add_executable(embed_swarmplan main.cc)
target_link_libraries(embed_swarmplan PRIVATE swarmplan::core)
