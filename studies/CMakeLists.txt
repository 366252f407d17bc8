# wedgeshift_studies: design trade studies (study files, samplers, evaluation, SQLite store,
# analysis, report). Depends on core + io (whose sqlite_store.h is the only SQLite user). MPI lives in wedgeshift_studies_mpi (the
# study's MPI runner and the coordinator/worker loop it shares with design's,
# mpi/mpi_farm.h), so everything else builds without it.
file(GLOB STUDIES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(wedgeshift_studies STATIC ${STUDIES_SOURCES})
wedgeshift_install_library(wedgeshift_studies studies)  # include root, install, wedgeshift::studies
target_link_libraries(wedgeshift_studies PUBLIC wedgeshift_io wedgeshift_core)
target_compile_options(wedgeshift_studies PRIVATE -Wall -Wextra)
find_package(Threads REQUIRED)
target_link_libraries(wedgeshift_studies PUBLIC Threads::Threads)

find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_library(wedgeshift_studies_mpi STATIC ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_runner.cc
              ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_farm.cc)
  target_link_libraries(wedgeshift_studies_mpi PUBLIC wedgeshift_studies PRIVATE MPI::MPI_CXX)
  set(WEDGESHIFT_HAVE_MPI ON CACHE INTERNAL "studies built with MPI")
else()
  add_library(wedgeshift_studies_mpi STATIC ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_stub.cc)
  target_link_libraries(wedgeshift_studies_mpi PUBLIC wedgeshift_studies)
  set(WEDGESHIFT_HAVE_MPI OFF CACHE INTERNAL "studies built with MPI")
endif()
target_compile_options(wedgeshift_studies_mpi PRIVATE -Wall -Wextra)
wedgeshift_install_library(wedgeshift_studies_mpi studies_mpi NO_HEADERS)

# The `study` and `study-report` subcommands (app/cli/study_command.cc) need these.

# Per-point calibration (studies/nested/): the evaluator's hook bound to optim/. A library of its
# own, linked into the tool after wedgeshift_studies_mpi (see optim/CMakeLists.txt: MUMPS's
# libmpiseq must not precede OpenMPI), so wedgeshift_studies itself stays free of Ipopt.
add_library(wedgeshift_studies_nested STATIC ${CMAKE_CURRENT_SOURCE_DIR}/nested/nested_calibration.cc)
target_link_libraries(wedgeshift_studies_nested PUBLIC wedgeshift_studies wedgeshift_optim)
target_compile_options(wedgeshift_studies_nested PRIVATE -Wall -Wextra)
