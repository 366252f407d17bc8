# wedgeshift_design: actuator design optimisation (issue 10): design problem files, the nested
# robust calibration per shift (optim/), the store of evaluated designs (io/sqlite_store.h), the global stage
# (a sampled batch through the threaded or MPI runner, or NLopt through optim's back end,
# optim/nlopt_solver.h), the local polish and the
# epsilon-constraint Pareto sweep. Depends on optim + studies + core + io.
find_package(Threads REQUIRED)
file(GLOB DESIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(wedgeshift_design STATIC ${DESIGN_SOURCES})
# wedgeshift::design (headers: design/*.h).
wedgeshift_install_library(wedgeshift_design design)
target_link_libraries(wedgeshift_design PUBLIC wedgeshift_optim wedgeshift_studies wedgeshift_io
                      wedgeshift_core PRIVATE Threads::Threads)
target_compile_options(wedgeshift_design PRIVATE -Wall -Wextra)

# `mpirun -n K wedgeshift design ...` (design_mpi.h): one TU of its own, like the studies' MPI
# library, so everything else builds without MPI.
if(WEDGESHIFT_HAVE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_library(wedgeshift_design_mpi STATIC ${CMAKE_CURRENT_SOURCE_DIR}/mpi/design_mpi.cc)
  # OpenMPI's libraries come through wedgeshift_studies_mpi only (MPI's headers here): linking
  # MPI::MPI_CXX again, after optim, moved libmpi behind Ipopt's libdmumps_seq on the tool's
  # link line, whose dummy MPI_Comm_rank then made every rank rank 0 of 1.
  target_link_libraries(wedgeshift_design_mpi PUBLIC wedgeshift_design wedgeshift_studies_mpi)
  target_include_directories(wedgeshift_design_mpi PRIVATE
                             $<TARGET_PROPERTY:MPI::MPI_CXX,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_definitions(wedgeshift_design_mpi PRIVATE
                             $<TARGET_PROPERTY:MPI::MPI_CXX,INTERFACE_COMPILE_DEFINITIONS>)
else()
  add_library(wedgeshift_design_mpi STATIC ${CMAKE_CURRENT_SOURCE_DIR}/mpi/design_mpi_stub.cc)
  target_link_libraries(wedgeshift_design_mpi PUBLIC wedgeshift_design)
endif()
target_compile_options(wedgeshift_design_mpi PRIVATE -Wall -Wextra)
wedgeshift_install_library(wedgeshift_design_mpi design_mpi NO_HEADERS)

# The `design` subcommand (app/cli/design_command.cc). OpenMPI's libraries precede Ipopt's
# (MUMPS's fake MPI symbols) on the tool's link line through wedgeshift_studies_mpi; the
# design_mpi test checks the ranks really are ranks.
