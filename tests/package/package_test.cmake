# ctest: the installed package works for a project outside the tree.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... [-DLAUNCHER=ccache] -P package_test.cmake
# 1. cmake --install BUILD_DIR --prefix WORK_DIR/prefix
# 2. configure + build tests/package/consumer with CMAKE_PREFIX_PATH=WORK_DIR/prefix
# 3. run a shipped scenario with the installed `wedgeshift simulate` and with the consumer,
#    which checks that the shift completes and that both give the same shift time.
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "package_test: -D${v}=... is required")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "package_test: ${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${WORK_DIR}/prefix")
file(REMOVE_RECURSE "${WORK_DIR}")
run("install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(f lib/cmake/wedgeshift/wedgeshiftConfig.cmake
          lib/cmake/wedgeshift/wedgeshiftConfigVersion.cmake
          include/wedgeshift/core/sim/simulate.h include/wedgeshift/io/scenario_file.h
          include/wedgeshift/design/design_engine.h
          bin/wedgeshift share/wedgeshift/data/scenarios/a_shift_only_1_2.yaml)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "package_test: the install lacks ${f}")
  endif()
endforeach()

set(launcher "")
if(LAUNCHER)
  set(launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()
run("configure consumer" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/package/consumer"
    -B "${WORK_DIR}/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_PREFIX_PATH=${prefix}" ${launcher})
run("build consumer" ${CMAKE_COMMAND} --build "${WORK_DIR}/consumer")

set(scenario "${prefix}/share/wedgeshift/data/scenarios/a_shift_only_1_2.yaml")
run("installed CLI" "${prefix}/bin/wedgeshift" simulate "${scenario}" --out "${WORK_DIR}/run")
run("consumer" "${WORK_DIR}/consumer/consumer" "${scenario}" "${WORK_DIR}/run/metrics.json")
message(STATUS "${last_output}")
file(REMOVE_RECURSE "${WORK_DIR}")
