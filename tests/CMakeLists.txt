# --- Tests: one executable per module ---
# swarmplan_test(MODULE <module> SOURCES a_test.cc ...) builds swarmplan_tests_<module> from these
# files of tests/, linking only swarmplan_lib_<module> (its DEPS come with it) and GoogleTest,
# and labels its tests <module>: `ctest -L planner` runs the planner module's tests. MODULE apps
# is the group of the tests that drive the swarmplan executable (or need every module): it links
# swarmplan_all, builds after the CLI and alone gets SWARMPLAN_CLI (testing::runCli).
#
# Adding a test file tests/x_test.cc: add it to the SOURCES of exactly one group below, the
# LOWEST module whose layers (its DEPS in the root CMakeLists.txt, closed transitively) contain
# every src/swarmplan/ folder that the file and the tests/*.h helpers it uses include; a test
# that runs the CLI goes to apps. Configure fails when a tests/*_test.cc is in no group or in
# two, and Layers.TestIncludeDirections (layers_test.cc) fails when a file includes a folder
# above its group, reading the table from build/generated/test_groups.txt.
find_package(GTest REQUIRED)
include(GoogleTest)

set(SWARMPLAN_TEST_GROUPS_FILE ${CMAKE_BINARY_DIR}/generated/test_groups.txt)
file(WRITE ${SWARMPLAN_TEST_GROUPS_FILE} "")
set_property(GLOBAL PROPERTY SWARMPLAN_TEST_FILES "")
set_property(GLOBAL PROPERTY SWARMPLAN_TEST_ERRORS "")

function(swarmplan_test)
  cmake_parse_arguments(T "" "MODULE;LABEL" "SOURCES" ${ARGN})
  if(T_UNPARSED_ARGUMENTS OR NOT T_MODULE OR NOT T_SOURCES)
    message(FATAL_ERROR "usage: swarmplan_test(MODULE <module or apps> SOURCES <x_test.cc> ...)")
  endif()
  if(NOT T_MODULE STREQUAL "apps" AND NOT T_MODULE IN_LIST SWARMPLAN_MODULES)
    message(FATAL_ERROR "swarmplan_test: '${T_MODULE}' is neither a module (swarmplan_module) nor apps")
  endif()
  foreach(src IN LISTS T_SOURCES)
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
      set_property(GLOBAL APPEND PROPERTY SWARMPLAN_TEST_ERRORS
                   "tests/${src} is listed in the test group '${T_MODULE}' but does not exist")
    endif()
    get_property(other GLOBAL PROPERTY SWARMPLAN_TEST_GROUP_${src})
    if(other)
      set_property(GLOBAL APPEND PROPERTY SWARMPLAN_TEST_ERRORS
                   "tests/${src} is in two test groups, '${other}' and '${T_MODULE}': keep it in one, the lowest module whose layers contain what it includes")
    endif()
    set_property(GLOBAL PROPERTY SWARMPLAN_TEST_GROUP_${src} ${T_MODULE})
    set_property(GLOBAL APPEND PROPERTY SWARMPLAN_TEST_FILES ${src})
  endforeach()

  # LABEL: a second executable of the group whose tests carry this label instead of the
  # module's and run one at a time (px4: real-time PX4 SITL flights, `ctest -L px4`; netns:
  # real-time launches across network namespaces, whose flights miss their timing on 2 cores
  # beside other tests, and whose stale-namespace sweep must not meet another test's launcher).
  set(t swarmplan_tests_${T_MODULE})
  set(labels ${T_MODULE})
  set(serial FALSE)
  if(T_LABEL)
    set(t swarmplan_tests_${T_MODULE}_${T_LABEL})
    set(labels ${T_LABEL})  # one label (a list would not pass through gtest_discover_tests)
    set(serial TRUE)
  endif()
  list(TRANSFORM T_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE paths)
  add_executable(${t} ${paths})
  if(T_MODULE STREQUAL "apps")
    target_link_libraries(${t} PRIVATE swarmplan_all)
    target_compile_definitions(${t} PRIVATE SWARMPLAN_CLI="$<TARGET_FILE:swarmplan>")
    add_dependencies(${t} swarmplan)
  else()
    target_link_libraries(${t} PRIVATE swarmplan_lib_${T_MODULE})
  endif()
  target_link_libraries(${t} PRIVATE GTest::gtest GTest::gtest_main)
  # Paths only (no build dependency), so every group gets them.
  target_compile_definitions(${t} PRIVATE SWARMPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             SWARMPLAN_LAYERS_FILE="${SWARMPLAN_LAYERS_FILE}"
                             SWARMPLAN_TEST_GROUPS_FILE="${SWARMPLAN_TEST_GROUPS_FILE}")
  gtest_discover_tests(${t} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${labels}" TIMEOUT 600 RUN_SERIAL ${serial})
  string(REPLACE ";" " " files_text "${T_SOURCES}")
  file(APPEND ${SWARMPLAN_TEST_GROUPS_FILE} "${T_MODULE}: ${files_text}\n")
endfunction()

# The table: every tests/*_test.cc, in the group of its lowest module (layers bottom up).
swarmplan_test(MODULE common SOURCES atomic_file_test.cc layers_test.cc rng_test.cc)
swarmplan_test(MODULE map SOURCES map_box_clearance_test.cc map_esdf_test.cc map_forest_test.cc map_json_test.cc
               map_obstacle_field_test.cc map_obstacles_test.cc map_occupancy_test.cc
               map_raycast_test.cc)
swarmplan_test(MODULE traj SOURCES bspline_test.cc trajectory_distance_test.cc
               trajectory_msg_test.cc)
swarmplan_test(MODULE comm SOURCES sim_network_test.cc)
swarmplan_test(MODULE frontend SOURCES astar_test.cc frontend_forest_test.cc
               frontend_topo_stages_test.cc topo_prm_test.cc)
swarmplan_test(MODULE optim SOURCES optim_cost_test.cc optimizer_test.cc
               smoothness_preconditioner_test.cc)
swarmplan_test(MODULE analysis SOURCES flight_metrics_test.cc)
swarmplan_test(MODULE viz SOURCES replay_data_test.cc)
swarmplan_test(MODULE planner SOURCES planner_stages_test.cc planner_verdict_test.cc)
swarmplan_test(MODULE swarm SOURCES agent_test.cc brake_free_test.cc brake_test.cc check_backoff_test.cc
               clock_sync_test.cc delay_check_test.cc inbound_test.cc outbox_test.cc
               peer_audit_test.cc)
swarmplan_test(MODULE sim SOURCES peers_in_range_test.cc quadrotor_test.cc)
swarmplan_test(MODULE perception SOURCES perception_depth_camera_test.cc
               perception_fused_map_test.cc)
swarmplan_test(MODULE config SOURCES input_limits_test.cc planner_pipeline_test.cc scenario_loader_test.cc)
swarmplan_test(MODULE setup SOURCES agent_stats_test.cc liveness_test.cc parameters_test.cc
               perception_conservative_test.cc perception_drone_test.cc)
swarmplan_test(MODULE runtime SOURCES px4_offboard_test.cc recording_log_test.cc runtime_child_test.cc
               runtime_parts_test.cc)
swarmplan_test(MODULE run SOURCES clock_offset_test.cc inbound_sim_test.cc parallel_sim_test.cc
               perception_swarm_test.cc planner_forest_test.cc sim_windows_test.cc
               swarm_sim_test.cc)
swarmplan_test(MODULE bench SOURCES bench_confidence_test.cc bench_plots_test.cc
               bench_report_test.cc bench_suite_test.cc enum_names_test.cc)
swarmplan_test(MODULE dds SOURCES dds_codec_test.cc dds_process_test.cc dds_transport_test.cc
               inbound_recorder_test.cc px4_participants_test.cc security_check_test.cc)
swarmplan_test(MODULE apps SOURCES bad_input_test.cc bench_cli_test.cc cli_map_test.cc
               cli_numbers_test.cc cli_sim_test.cc dds_clock_offset_test.cc dds_security_test.cc
               output_files_test.cc runtime_launch_test.cc)
swarmplan_test(MODULE apps LABEL netns SOURCES runtime_netns_test.cc)
swarmplan_test(MODULE apps LABEL px4 SOURCES px4_sitl_test.cc)

file(GLOB SWARMPLAN_TEST_SOURCES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
get_property(SWARMPLAN_LISTED_TESTS GLOBAL PROPERTY SWARMPLAN_TEST_FILES)
foreach(f IN LISTS SWARMPLAN_TEST_SOURCES)
  if(NOT f IN_LIST SWARMPLAN_LISTED_TESTS)
    set_property(GLOBAL APPEND PROPERTY SWARMPLAN_TEST_ERRORS
                 "tests/${f} is in no test group: add it to the SOURCES of one swarmplan_test() in tests/CMakeLists.txt, the lowest module whose layers contain every src/swarmplan/ folder it includes (apps when it runs the CLI)")
  endif()
endforeach()
get_property(SWARMPLAN_TEST_ERRORS GLOBAL PROPERTY SWARMPLAN_TEST_ERRORS)
if(SWARMPLAN_TEST_ERRORS)
  list(JOIN SWARMPLAN_TEST_ERRORS "\n  " text)
  message(FATAL_ERROR "Test groups (tests/CMakeLists.txt):\n  ${text}")
endif()

# The viewer's tests (Node: headless Chromium via playwright-core, @mcap/core): each flies its own
# short launch3 run with the CLI.
add_test(NAME viewer.page COMMAND ${SWARMPLAN_NODE} ${SWARMPLAN_VIEWER_DIR}/test/view_test.mjs
         --cli $<TARGET_FILE:swarmplan> --work ${CMAKE_BINARY_DIR}/test_viewer_page
         WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
add_test(NAME viewer.export_mcap COMMAND ${SWARMPLAN_NODE} ${SWARMPLAN_VIEWER_DIR}/test/mcap_test.mjs
         --cli $<TARGET_FILE:swarmplan> --work ${CMAKE_BINARY_DIR}/test_viewer_mcap
         WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(viewer.page viewer.export_mcap PROPERTIES TIMEOUT 120 LABELS apps)

# The installed package, built and used by an outside project (examples/embed) as a user would.
add_test(NAME Install.EmbedExampleBuildsAndRuns
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DSANITIZE=${SWARMPLAN_SANITIZE}
                 -P ${CMAKE_SOURCE_DIR}/cmake/test_embed.cmake
         WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(Install.EmbedExampleBuildsAndRuns PROPERTIES TIMEOUT 900 LABELS apps)
