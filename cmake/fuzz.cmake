# libFuzzer targets (fuzz/*_fuzz.cc), built with -DSWARMPLAN_FUZZ=ON and clang in their own build
# directory (every module is then compiled with ASan + UBSan + fuzzer coverage):
#   cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS=-O1 -DCMAKE_C_COMPILER=clang \
#         -DCMAKE_CXX_COMPILER=clang++ -DSWARMPLAN_FUZZ=ON -DSWARMPLAN_BENCH=OFF   (or: make fuzz)
#   cmake --build build-fuzz --target fuzz_targets -j2
#   build-fuzz/fuzz_scenario_loader fuzz/corpus/scenario_loader -max_total_time=60
# scripts/run-fuzz.sh runs each target for a bounded time on a copy of its seed corpus.
set(SWARMPLAN_FUZZ_TARGETS "")
function(swarmplan_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} ${CMAKE_SOURCE_DIR}/fuzz/${name}_fuzz.cc ${F_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(SWARMPLAN_FUZZ_TARGETS ${SWARMPLAN_FUZZ_TARGETS} fuzz_${name} PARENT_SCOPE)
endfunction()

swarmplan_fuzz_target(scenario_loader LIBS swarmplan_lib_config)
swarmplan_fuzz_target(bench_suite LIBS swarmplan_lib_bench)
swarmplan_fuzz_target(input_file LIBS swarmplan_lib_config)
# The decoder without the rest of the DDS layer: message_codec.cc, drone_state_msg.cc and the
# idlc-generated types.
swarmplan_fuzz_target(trajectory_decoder SOURCES ${CMAKE_SOURCE_DIR}/src/swarmplan/dds/message_codec.cc
                      ${CMAKE_SOURCE_DIR}/src/swarmplan/dds/drone_state_msg.cc
                      LIBS swarmplan_lib_swarm swarmplan_dds_idl CycloneDDS::ddsc)
target_include_directories(fuzz_trajectory_decoder PRIVATE ${CMAKE_BINARY_DIR})
add_custom_target(fuzz_targets DEPENDS ${SWARMPLAN_FUZZ_TARGETS})
