cmake_minimum_required(VERSION 3.22)
project(swarmplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SWARMPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SWARMPLAN_BENCH "Build Google Benchmark micro-benchmarks" ON)
if(SWARMPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Threads REQUIRED)

# Git commit recorded in every result file (swarmplan::gitCommit()), regenerated at every build.
set(SWARMPLAN_GIT_COMMIT_CC ${CMAKE_BINARY_DIR}/generated/git_commit.cc)
set(SWARMPLAN_GIT_COMMIT_CMD ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${SWARMPLAN_GIT_COMMIT_CC}
    -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake)
execute_process(COMMAND ${SWARMPLAN_GIT_COMMIT_CMD})
add_custom_target(swarmplan_git_commit ALL COMMAND ${SWARMPLAN_GIT_COMMIT_CMD}
                  BYPRODUCTS ${SWARMPLAN_GIT_COMMIT_CC} COMMENT "Recording the git commit")

file(GLOB_RECURSE SWARMPLAN_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/swarmplan/*.cc)
# --- DDS ---
# Distributed runtime transport over Cyclone DDS 0.10 (src/swarmplan/dds/, types in idl/):
# a separate library swarmplan_dds so that swarmplan_core never depends on DDS. It is linked
# into the CLI, the tests and the benchmarks at the end of this file (deferred: those targets
# are defined further down).
list(FILTER SWARMPLAN_CORE_SOURCES EXCLUDE REGEX "/src/swarmplan/dds/")
find_package(CycloneDDS 0.10 REQUIRED)
enable_language(C)  # idlc generates C
idlc_generate(TARGET swarmplan_dds_idl BASE_DIR ${CMAKE_SOURCE_DIR}
              FILES ${CMAKE_SOURCE_DIR}/idl/swarmplan_msgs.idl)  # -> build/idl/swarmplan_msgs.h
file(GLOB_RECURSE SWARMPLAN_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/swarmplan/dds/*.cc)
add_library(swarmplan_dds STATIC ${SWARMPLAN_DDS_SOURCES})
target_include_directories(swarmplan_dds PUBLIC ${CMAKE_CURRENT_BINARY_DIR})  # generated header
target_compile_options(swarmplan_dds PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>)
target_link_libraries(swarmplan_dds PUBLIC swarmplan_core CycloneDDS::ddsc PRIVATE swarmplan_dds_idl)
function(swarmplan_link_dds)
  foreach(target swarmplan swarmplan_tests swarmplan_bench)
    if(TARGET ${target})
      target_link_libraries(${target} PRIVATE swarmplan_dds)
    endif()
  endforeach()
  if(TARGET swarmplan_bench)
    target_compile_definitions(swarmplan_bench PRIVATE
                               SWARMPLAN_DDS_LOOPBACK_XML="${CMAKE_SOURCE_DIR}/configs/dds/loopback.xml")
  endif()
endfunction()
cmake_language(DEFER CALL swarmplan_link_dds)
# --- end DDS ---
add_library(swarmplan_core STATIC ${SWARMPLAN_CORE_SOURCES} ${SWARMPLAN_GIT_COMMIT_CC})
add_dependencies(swarmplan_core swarmplan_git_commit)
target_include_directories(swarmplan_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_compile_options(swarmplan_core PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(swarmplan_core PUBLIC Eigen3::Eigen NLopt::nlopt yaml-cpp nlohmann_json::nlohmann_json
                      fmt::fmt PkgConfig::CAIRO Threads::Threads)

file(GLOB SWARMPLAN_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/*.cc)
add_executable(swarmplan ${SWARMPLAN_APP_SOURCES})
target_compile_options(swarmplan PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(swarmplan PRIVATE swarmplan_core)
target_link_libraries(swarmplan PRIVATE CLI11::CLI11)

# --- viewer (swarmplan view / export) ---
# viewer/build.mjs bundles viewer/src with three.js (npm packages pinned in viewer/package-lock.json,
# installed by scripts/install-deps.sh) into one script and a C++ source embedding it, so the
# page `swarmplan view` writes works from anywhere without the network. `export` runs
# viewer/export_mcap.mjs from the source tree with this node.
find_program(SWARMPLAN_NODE node REQUIRED)
set(SWARMPLAN_VIEWER_DIR ${CMAKE_SOURCE_DIR}/viewer)
if(NOT EXISTS ${SWARMPLAN_VIEWER_DIR}/node_modules/three)
  message(FATAL_ERROR "viewer/node_modules is missing: run scripts/install-deps.sh (npm ci in viewer/)")
endif()
file(GLOB SWARMPLAN_VIEWER_SOURCES CONFIGURE_DEPENDS ${SWARMPLAN_VIEWER_DIR}/src/*.js)
set(SWARMPLAN_REPLAY_SCRIPT_CC ${CMAKE_BINARY_DIR}/generated/replay_script.cc)
add_custom_command(
  OUTPUT ${SWARMPLAN_REPLAY_SCRIPT_CC}
  COMMAND ${SWARMPLAN_NODE} ${SWARMPLAN_VIEWER_DIR}/build.mjs ${CMAKE_BINARY_DIR}/generated/replay.js
          ${SWARMPLAN_REPLAY_SCRIPT_CC}
  DEPENDS ${SWARMPLAN_VIEWER_SOURCES} ${SWARMPLAN_VIEWER_DIR}/build.mjs
          ${SWARMPLAN_VIEWER_DIR}/package-lock.json
  COMMENT "Bundling the replay viewer (three.js) into replay_script.cc"
  VERBATIM)
target_sources(swarmplan PRIVATE ${SWARMPLAN_REPLAY_SCRIPT_CC})
target_include_directories(swarmplan PRIVATE ${CMAKE_SOURCE_DIR}/apps)
# One literal of ~600 kB: longer than ISO C++'s minimum a compiler must accept, fine for GCC/Clang.
set_source_files_properties(${SWARMPLAN_REPLAY_SCRIPT_CC} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)
target_compile_definitions(swarmplan PRIVATE SWARMPLAN_VIEWER_DIR="${SWARMPLAN_VIEWER_DIR}"
                           SWARMPLAN_NODE_EXECUTABLE="${SWARMPLAN_NODE}")
# --- end viewer ---

enable_testing()
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB SWARMPLAN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*_test.cc)
add_executable(swarmplan_tests ${SWARMPLAN_TEST_SOURCES})
target_link_libraries(swarmplan_tests PRIVATE swarmplan_core GTest::gtest GTest::gtest_main)
target_compile_definitions(swarmplan_tests PRIVATE SWARMPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           SWARMPLAN_CLI="$<TARGET_FILE:swarmplan>")
add_dependencies(swarmplan_tests swarmplan)
gtest_discover_tests(swarmplan_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# The viewer's tests (Node: headless Chromium via playwright-core, @mcap/core): each flies its own
# short launch3 run with the CLI.
add_test(NAME viewer.page COMMAND ${SWARMPLAN_NODE} ${SWARMPLAN_VIEWER_DIR}/test/view_test.mjs
         --cli $<TARGET_FILE:swarmplan> --work ${CMAKE_BINARY_DIR}/test_viewer_page)
add_test(NAME viewer.export_mcap COMMAND ${SWARMPLAN_NODE} ${SWARMPLAN_VIEWER_DIR}/test/mcap_test.mjs
         --cli $<TARGET_FILE:swarmplan> --work ${CMAKE_BINARY_DIR}/test_viewer_mcap)
set_tests_properties(viewer.page viewer.export_mcap PROPERTIES TIMEOUT 120)

if(SWARMPLAN_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB SWARMPLAN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*_bench.cc)
  if(SWARMPLAN_BENCH_SOURCES)
    add_executable(swarmplan_bench ${SWARMPLAN_BENCH_SOURCES})
    target_link_libraries(swarmplan_bench PRIVATE swarmplan_core benchmark::benchmark benchmark::benchmark_main)
    target_compile_definitions(swarmplan_bench PRIVATE SWARMPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()
endif()
