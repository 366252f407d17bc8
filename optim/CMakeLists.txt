# wedgeshift_optim: shift-calibration optimisation on Ipopt and NLopt (issue 6). Depends on core
# and the config I/O library (problem files, scenarios); core never depends on it.
find_package(NLopt 2.7 REQUIRED CONFIG
             PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx NO_DEFAULT_PATH)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Threads REQUIRED)

file(GLOB OPTIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(wedgeshift_optim STATIC ${OPTIM_SOURCES})
wedgeshift_install_library(wedgeshift_optim optim)  # include root, install, wedgeshift::optim
target_link_libraries(wedgeshift_optim PUBLIC wedgeshift_core wedgeshift_io
                      PRIVATE PkgConfig::IPOPT NLopt::nlopt_cxx Threads::Threads)
target_compile_options(wedgeshift_optim PRIVATE -Wall -Wextra)

# The `optimise` subcommand (app/cli/optimise_command.cc). Linked after the studies' MPI
# library on purpose: Debian's MUMPS (Ipopt's linear solver) ships libmpiseq, which exports
# dummy C MPI symbols (MPI_Init, MPI_Comm_rank); with Ipopt first in the executable's
# libraries they shadow OpenMPI's and every `study` rank believes it is rank 0 of 1.
