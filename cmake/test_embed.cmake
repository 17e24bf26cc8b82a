# ctest Install.EmbedExampleBuildsAndRuns: installs this build into a scratch prefix, builds
# examples/embed against the installed package as an outside project would, and runs it.
# -DBUILD_DIR, -DSOURCE_DIR, -DBUILD_TYPE, optional -DSANITIZE=ON (the ASan build's flags).
set(prefix ${BUILD_DIR}/embed-test/prefix)
set(build ${BUILD_DIR}/embed-test/build)
file(REMOVE_RECURSE ${BUILD_DIR}/embed-test)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
set(flags "")
if(SANITIZE)
  set(flags -DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined)
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/embed -B ${build} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} ${flags})
run(${CMAKE_COMMAND} --build ${build} -j 2)
run(${build}/embed_swarmplan)
message("${last_output}")
foreach(expected "planned:" "agent 0 at goal" "agent 1 at goal")
  string(FIND "${last_output}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "embed_swarmplan did not print '${expected}':\n${last_output}")
  endif()
endforeach()
