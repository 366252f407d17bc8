find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per library; the sources mirror the library tree.
file(GLOB_RECURSE CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cc)
add_executable(core_tests ${CORE_TESTS})
target_link_libraries(core_tests PRIVATE wedgeshift_core GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE WEDGESHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)

# The dependency order of the tree (.ci/layering): the tree passes, a planted upward include
# or link fails.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering.tree COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/.ci/layering
         --root ${PROJECT_SOURCE_DIR})
add_test(NAME layering.planted_violations_fail
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layering/planted_violation_test.py)

# The golden check (tests/golden/golden.py): the shipped paper, optimise, fit, study and design
# jobs' outputs, number for number, against tests/data/golden/digests.json. Release only
# (.ci/sanitize leaves it out): the outputs name build/golden/.
add_test(NAME golden.shipped_jobs
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden.py
                 --tool $<TARGET_FILE:wedgeshift>)
set_tests_properties(golden.shipped_jobs PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)

# io/ (files: YAML, CSV, SQLite, run folders): its own binary, no tool needed.
file(GLOB_RECURSE IO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*_test.cc)
add_executable(io_tests ${IO_TESTS})
target_link_libraries(io_tests PRIVATE wedgeshift_io GTest::gtest_main)
target_compile_definitions(io_tests PRIVATE WEDGESHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(io_tests DISCOVERY_TIMEOUT 60)

file(GLOB_RECURSE APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*_test.cc)
add_executable(app_tests ${APP_TESTS})
target_link_libraries(app_tests PRIVATE wedgeshift_io GTest::gtest_main)
target_compile_definitions(app_tests PRIVATE WEDGESHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             WEDGESHIFT_CLI="$<TARGET_FILE:wedgeshift>")
add_dependencies(app_tests wedgeshift)
gtest_discover_tests(app_tests DISCOVERY_TIMEOUT 60)

# Benchmarks (Google Benchmark): timings live here, never in the unit tests.
if(WEDGESHIFT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cc)
  add_executable(wedgeshift_bench ${BENCH_SOURCES})
  target_link_libraries(wedgeshift_bench PRIVATE wedgeshift_io wedgeshift_optim benchmark::benchmark)
  target_compile_definitions(wedgeshift_bench PRIVATE WEDGESHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# calib/ (fits to logs, Ceres): its own binary.
file(GLOB_RECURSE CALIB_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/calib/*_test.cc)
add_executable(calib_tests ${CALIB_TESTS})
target_link_libraries(calib_tests PRIVATE wedgeshift_calib GTest::gtest_main)
target_compile_definitions(calib_tests PRIVATE WEDGESHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               WEDGESHIFT_CLI="$<TARGET_FILE:wedgeshift>")
add_dependencies(calib_tests wedgeshift)
gtest_discover_tests(calib_tests DISCOVERY_TIMEOUT 60)
if(TARGET wedgeshift_bench)
  target_link_libraries(wedgeshift_bench PRIVATE wedgeshift_calib)  # tests/bench/fit_bench.cc
endif()

# studies/ (issue 9): samplers, analysis, study files, and the `study` command run as a user
# runs it (threads, SIGKILL + resume, 2 MPI ranks).
file(GLOB_RECURSE STUDIES_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/studies/*_test.cc)
add_executable(studies_tests ${STUDIES_TESTS})
target_link_libraries(studies_tests PRIVATE wedgeshift_studies_nested GTest::gtest_main)
# The tests' MPI runs (mpiexec -np 2) need MPI, and a build without sanitizers: OpenMPI is not
# built with them, its own allocations and threads give LeakSanitizer and TSan reports. With
# no mpiexec the tests skip their MPI part and run the rest (threads, resume, outputs).
if(WEDGESHIFT_HAVE_MPI AND NOT WEDGESHIFT_SANITIZE)
  set(STUDIES_MPIEXEC "${MPIEXEC_EXECUTABLE}")
else()
  set(STUDIES_MPIEXEC "")
endif()
target_compile_definitions(studies_tests PRIVATE WEDGESHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 WEDGESHIFT_CLI="$<TARGET_FILE:wedgeshift>"
                                                 WEDGESHIFT_MPIEXEC="${STUDIES_MPIEXEC}")
add_dependencies(studies_tests wedgeshift)
gtest_discover_tests(studies_tests DISCOVERY_TIMEOUT 60)
if(WEDGESHIFT_BUILD_BENCHMARKS)
  target_link_libraries(wedgeshift_bench PRIVATE wedgeshift_studies)  # tests/bench/study_bench.cc
endif()

# optim/ (issue 6): toy problems through every solver, the shift problem, the optimise command.
file(GLOB_RECURSE OPTIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/optim/*_test.cc)
add_executable(optim_tests ${OPTIM_TESTS})
target_link_libraries(optim_tests PRIVATE wedgeshift_optim GTest::gtest_main)
target_compile_definitions(optim_tests PRIVATE WEDGESHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               WEDGESHIFT_CLI="$<TARGET_FILE:wedgeshift>")
add_dependencies(optim_tests wedgeshift)
gtest_discover_tests(optim_tests DISCOVERY_TIMEOUT 60)
# Issue 26: the shift map (docs/scripts/shift_map.py): launch in 1st at 30 %, 1->2 ... 5->6, coast
# down 6->5 ... 2->1, a chain of runs with the starting calibrations; fails unless all ten
# shifts lock in time and hold their new gear (~6 s).
add_test(NAME app.shift_map_completes_all_ten_shifts
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/docs/scripts/shift_map.py
                 --tool $<TARGET_FILE:wedgeshift> --out ${CMAKE_CURRENT_BINARY_DIR}/shift_map --check)
set_tests_properties(app.shift_map_completes_all_ten_shifts PROPERTIES TIMEOUT 300)
# The same map with optimised calibrations: shift_map.py --optimise first optimises the map's
# ten problems (default solver and budget, ~15 s CPU) and runs the chain with them, each tuned
# at its own settled start and run from the state the previous shift leaves (it failed before
# a stuck block on a held plate could break away at a command step: the 2->3's off-going CB26).
add_test(NAME app.shift_map_optimised_completes_all_ten_shifts
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/docs/scripts/shift_map.py
                 --tool $<TARGET_FILE:wedgeshift> --out ${CMAKE_CURRENT_BINARY_DIR}/shift_map_optimised
                 --optimise --check)
set_tests_properties(app.shift_map_optimised_completes_all_ten_shifts PROPERTIES TIMEOUT 600)
# Long tests (label `long`, not in the default suite): -DWEDGESHIFT_LONG_TESTS=ON adds them,
# `ctest -L long` runs them. The whole issue-26 batch on the default budget (~1 min on 2 cores).
option(WEDGESHIFT_LONG_TESTS "Add the long tests (label long)" OFF)
if(WEDGESHIFT_LONG_TESTS)
  add_test(NAME optim.all_shifts_full_batch
           COMMAND optim_tests --gtest_filter=AllShiftsBatch.FullBatch*)
  set_tests_properties(optim.all_shifts_full_batch PROPERTIES LABELS long TIMEOUT 900
                       ENVIRONMENT WEDGESHIFT_LONG_TESTS=1 RUN_SERIAL TRUE)
endif()
# design/ (issue 10): the design search on a toy nested problem (known optimum, resume
# after SIGKILL, the self-locking constraint binding) and `wedgeshift design` on a tiny problem
# (threads, 2 MPI ranks, SIGKILL inside the sampled batch).
file(GLOB_RECURSE DESIGN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/design/*_test.cc)
add_executable(design_tests ${DESIGN_TESTS})
target_link_libraries(design_tests PRIVATE wedgeshift_design GTest::gtest_main)
target_compile_definitions(design_tests PRIVATE WEDGESHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                WEDGESHIFT_CLI="$<TARGET_FILE:wedgeshift>"
                                                WEDGESHIFT_MPIEXEC="${STUDIES_MPIEXEC}")
add_dependencies(design_tests wedgeshift)
gtest_discover_tests(design_tests DISCOVERY_TIMEOUT 60)
# The tests of every multi-threaded path, alone, for the ThreadSanitizer run of .ci/sanitize
# (which builds only this target and the tool: TSan rebuilds the libraries, and the rest of the
# suite does not need it). .ci/sanitize's TSAN_TESTS picks the tests that use threads:
#   core/app   ShiftScenarios.ConcurrentRunsShareNothing (simulations on 8 threads)
#   optim      ShiftProblem.TwoThreadsEqualOne (the optimiser's parallel points and stencils),
#              AutoParallel.* (auto's basins polished in parallel: slot leasing, forked trackers),
#              AllShiftsBatch.OneDcm... (`optimise` batch, --jobs 2, through the TSan tool)
#   calib      ExactJacobian.* and Fit.Multistart... (fit residuals and Jacobians, 2 threads)
#   core       RunInBatches.* (the batch runner study and design share: delivery, errors)
#   studies    StudyCli.JobsOneAndTwo... (`study --jobs 2`, through the TSan tool)
#   design     ToyDesign.SampledBatchOnThreads... (in process) and DesignBatchCli.Threads...
#              (`design --jobs 2`, through the TSan tool)
# MPI is left out (WEDGESHIFT_MPIEXEC empty: those tests skip their MPI part): OpenMPI is not
# built with TSan and its own threads give false reports. Add a file here when a new threaded
# path gains a test.
if(WEDGESHIFT_SANITIZE STREQUAL "thread")
  add_executable(concurrency_tests
    ${CMAKE_CURRENT_SOURCE_DIR}/app/shift_scenarios_test.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/core/common/batch_runner_test.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/optim/shift_problem_test.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/optim/auto_parallel_test.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/optim/all_shifts_batch_test.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/calib/exact_jacobian_test.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/calib/fit_test.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/studies/study_cli_test.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/design/toy_design_test.cc
    ${CMAKE_CURRENT_SOURCE_DIR}/design/design_batch_cli_test.cc)
  target_link_libraries(concurrency_tests PRIVATE wedgeshift_design wedgeshift_calib
                                                  wedgeshift_studies_nested GTest::gtest_main)
  target_compile_definitions(concurrency_tests PRIVATE WEDGESHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       WEDGESHIFT_CLI="$<TARGET_FILE:wedgeshift>"
                                                       WEDGESHIFT_MPIEXEC="")
  add_dependencies(concurrency_tests wedgeshift)
  gtest_discover_tests(concurrency_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "tsan:")
endif()

# The installed CMake package, used by a project outside the tree (tests/package/).
find_program(WEDGESHIFT_CCACHE ccache)
add_test(NAME package.install_and_consume
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test -DLAUNCHER=${WEDGESHIFT_CCACHE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/package/package_test.cmake)
set_tests_properties(package.install_and_consume PROPERTIES TIMEOUT 300)

# The Python module: pytest (Debian's python3-pytest) on tests/python against the built module.
if(TARGET wedgeshift_python)
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:wedgeshift_python>;WEDGESHIFT_SOURCE_DIR=${PROJECT_SOURCE_DIR};WEDGESHIFT_CLI=$<TARGET_FILE:wedgeshift>")
  add_dependencies(app_tests wedgeshift_python)  # `ninja app_tests` builds what ctest runs
endif()

# The docs check (.ci/docs, also a stage of .ci/run): no dead relative links or anchors in
# README.md and docs/, and docs/keys/*.md equal to `wedgeshift keys` (every key of every
# format documented); and its own tests on planted trees (tests/ci/docs_test.py).
find_program(WEDGESHIFT_PYTHON3 python3 REQUIRED)
add_test(NAME docs.check
  COMMAND ${WEDGESHIFT_PYTHON3} ${PROJECT_SOURCE_DIR}/.ci/docs --root ${PROJECT_SOURCE_DIR}
          --tool $<TARGET_FILE:wedgeshift>)
add_test(NAME docs.check_fails_on_dead_links_and_stale_keys
  COMMAND ${WEDGESHIFT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/ci/docs_test.py
          ${PROJECT_SOURCE_DIR}/.ci/docs)
set_tests_properties(docs.check docs.check_fails_on_dead_links_and_stale_keys PROPERTIES TIMEOUT 120)
# `ninja docs_keys` regenerates docs/keys/*.md with the tool just built (what docs.check compares).
add_custom_target(docs_keys
  COMMAND bash ${PROJECT_SOURCE_DIR}/docs/scripts/gen_keys.sh $<TARGET_FILE:wedgeshift>
  DEPENDS wedgeshift VERBATIM)
