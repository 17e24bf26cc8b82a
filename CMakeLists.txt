cmake_minimum_required(VERSION 3.22)
project(swarmplan VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SWARMPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SWARMPLAN_BENCH "Build Google Benchmark micro-benchmarks" ON)
option(SWARMPLAN_FUZZ "Build the libFuzzer targets of fuzz/ (clang; every module with ASan + UBSan + coverage)" OFF)
if(SWARMPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SWARMPLAN_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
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
find_package(CycloneDDS 0.10 REQUIRED)
# libcrypto: the DDS Security credentials, made and checked in process (dds/security_*.cc).
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)

# Git commit recorded in every result file (swarmplan::gitCommit()), regenerated at every build.
set(SWARMPLAN_GIT_COMMIT_CC ${CMAKE_BINARY_DIR}/generated/git_commit.cc)
set(SWARMPLAN_GIT_COMMIT_CMD ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${SWARMPLAN_GIT_COMMIT_CC}
    -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake)
execute_process(COMMAND ${SWARMPLAN_GIT_COMMIT_CMD})
add_custom_target(swarmplan_git_commit ALL COMMAND ${SWARMPLAN_GIT_COMMIT_CMD}
                  BYPRODUCTS ${SWARMPLAN_GIT_COMMIT_CC} COMMENT "Recording the git commit")

# --- Modules: one static library per folder of src/swarmplan/ ---
# swarmplan_module(NAME DEPS <modules it may use> LIBS <external libraries>) builds
# src/swarmplan/NAME/*.cc as swarmplan_lib_NAME (libswarmplan_NAME.a, alias and exported name swarmplan::NAME). DEPS are the
# layers below it (docs/design.md, "Architecture and layers"): a module links only them, and the
# test Layers.IncludeDirections fails when a file includes a folder outside their closure.
set(SWARMPLAN_LAYERS_FILE ${CMAKE_BINARY_DIR}/generated/layers.txt)
file(WRITE ${SWARMPLAN_LAYERS_FILE} "")
set(SWARMPLAN_MODULES "")
function(swarmplan_module name)
  cmake_parse_arguments(M "" "" "DEPS;LIBS;EXTRA_SOURCES" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/swarmplan/${name}/*.cc)
  set(t swarmplan_lib_${name})
  add_library(${t} STATIC ${srcs} ${M_EXTRA_SOURCES})
  add_library(swarmplan::${name} ALIAS ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME swarmplan_${name}
                        POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${t} PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/src>
                             $<INSTALL_INTERFACE:include>)
  target_compile_options(${t} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>)
  foreach(dep IN LISTS M_DEPS)
    target_link_libraries(${t} PUBLIC swarmplan_lib_${dep})
  endforeach()
  target_link_libraries(${t} PUBLIC ${M_LIBS})
  string(REPLACE ";" " " deps_text "${M_DEPS}")
  file(APPEND ${SWARMPLAN_LAYERS_FILE} "${name}: ${deps_text}\n")
  set(SWARMPLAN_MODULES ${SWARMPLAN_MODULES} ${name} PARENT_SCOPE)
endfunction()

swarmplan_module(common EXTRA_SOURCES ${SWARMPLAN_GIT_COMMIT_CC}
                 LIBS Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(swarmplan_lib_common swarmplan_git_commit)
swarmplan_module(map DEPS common)
swarmplan_module(traj DEPS common)
swarmplan_module(comm DEPS common)
swarmplan_module(frontend DEPS map)
swarmplan_module(optim DEPS map traj LIBS NLopt::nlopt)
swarmplan_module(analysis DEPS map)
swarmplan_module(viz DEPS analysis map traj LIBS PkgConfig::CAIRO)
swarmplan_module(planner DEPS frontend optim traj)
swarmplan_module(swarm DEPS planner traj)
swarmplan_module(sim DEPS analysis comm swarm traj)
swarmplan_module(perception DEPS map optim sim)
swarmplan_module(config DEPS comm map perception swarm LIBS yaml-cpp)
swarmplan_module(setup DEPS config map planner swarm perception sim)
swarmplan_module(runtime DEPS analysis sim traj)
swarmplan_module(run DEPS setup analysis config map perception planner sim swarm traj viz)
swarmplan_module(bench DEPS run config swarm viz)

# Distributed runtime over Cyclone DDS 0.10 (types in idl/): only the CLI, the tests and the
# benchmarks link it, so no other module depends on DDS.
idlc_generate(TARGET swarmplan_dds_idl BASE_DIR ${CMAKE_SOURCE_DIR}
              FILES ${CMAKE_SOURCE_DIR}/idl/swarmplan_msgs.idl)  # -> build/idl/swarmplan_msgs.h
# PX4's uXRCE-DDS types (px4_msgs::msg::dds_::*_) from PX4's own message definitions (msg/px4/,
# copied from the PX4 SITL kit) by scripts/px4_msg_to_idl.py -> build/idl/px4_msgs.h (docs/px4.md).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
file(GLOB SWARMPLAN_PX4_MSGS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/msg/px4/*.msg)
set(SWARMPLAN_PX4_IDL ${CMAKE_BINARY_DIR}/generated/idl/px4_msgs.idl)
add_custom_command(OUTPUT ${SWARMPLAN_PX4_IDL}
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/generated/idl
                   COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/scripts/px4_msg_to_idl.py
                           ${SWARMPLAN_PX4_IDL} ${SWARMPLAN_PX4_MSGS}
                   DEPENDS ${SWARMPLAN_PX4_MSGS} ${CMAKE_SOURCE_DIR}/scripts/px4_msg_to_idl.py
                   COMMENT "PX4 message definitions -> px4_msgs.idl")
idlc_generate(TARGET swarmplan_px4_idl BASE_DIR ${CMAKE_BINARY_DIR}/generated
              FILES ${SWARMPLAN_PX4_IDL})  # -> build/idl/px4_msgs.h
swarmplan_module(dds DEPS setup runtime comm config traj LIBS CycloneDDS::ddsc OpenSSL::Crypto)
target_include_directories(swarmplan_lib_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(swarmplan_lib_dds PRIVATE swarmplan_dds_idl swarmplan_px4_idl)

if(SWARMPLAN_FUZZ)
  include(cmake/fuzz.cmake)
endif()

# swarmplan::core: what embedding a planner and an Agent needs (layers 0-4).
add_library(swarmplan_core INTERFACE)
add_library(swarmplan::core ALIAS swarmplan_core)
set_target_properties(swarmplan_core PROPERTIES EXPORT_NAME core)
foreach(m common map traj comm frontend optim planner swarm)
  target_link_libraries(swarmplan_core INTERFACE swarmplan_lib_${m})
endforeach()
# Everything, for the CLI, the apps tests and the benchmarks.
add_library(swarmplan_all INTERFACE)
foreach(m IN LISTS SWARMPLAN_MODULES)
  target_link_libraries(swarmplan_all INTERFACE swarmplan_lib_${m})
endforeach()

file(GLOB SWARMPLAN_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/*.cc)
add_executable(swarmplan ${SWARMPLAN_APP_SOURCES})
target_compile_options(swarmplan PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(swarmplan PRIVATE swarmplan_all CLI11::CLI11)
target_compile_definitions(swarmplan PRIVATE SWARMPLAN_SOURCE_TREE="${CMAKE_SOURCE_DIR}")  # the PX4 kit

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

# Tests: one executable per module, labelled by module (tests/CMakeLists.txt, which holds the
# table of test files).
enable_testing()
add_subdirectory(tests)

if(SWARMPLAN_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB SWARMPLAN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*_bench.cc)
  if(SWARMPLAN_BENCH_SOURCES)
    add_executable(swarmplan_bench ${SWARMPLAN_BENCH_SOURCES})
    target_link_libraries(swarmplan_bench PRIVATE swarmplan_all benchmark::benchmark benchmark::benchmark_main)
    target_compile_definitions(swarmplan_bench PRIVATE SWARMPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                               SWARMPLAN_DDS_LOOPBACK_XML="${CMAKE_SOURCE_DIR}/configs/dds/loopback.xml")
  endif()
endif()

# --- Install: headers, the module libraries (without dds and bench) and a CMake package ---
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(SWARMPLAN_INSTALLED_MODULES ${SWARMPLAN_MODULES})
list(REMOVE_ITEM SWARMPLAN_INSTALLED_MODULES dds bench)
set(SWARMPLAN_INSTALLED_TARGETS swarmplan_core)
foreach(m IN LISTS SWARMPLAN_INSTALLED_MODULES)
  list(APPEND SWARMPLAN_INSTALLED_TARGETS swarmplan_lib_${m})
endforeach()
install(TARGETS ${SWARMPLAN_INSTALLED_TARGETS} EXPORT swarmplanTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(m IN LISTS SWARMPLAN_INSTALLED_MODULES)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/src/swarmplan/${m} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/swarmplan
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT swarmplanTargets NAMESPACE swarmplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swarmplan)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/swarmplanConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/swarmplanConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swarmplan)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/swarmplanConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/swarmplanConfig.cmake ${CMAKE_BINARY_DIR}/swarmplanConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swarmplan)
