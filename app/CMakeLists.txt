# wedgeshift: the command-line tool (flags → one library call → print).
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(wedgeshift ${CLI_SOURCES})
# Every library, in the order of the link line that the MPI runs were checked with: OpenMPI
# (through studies_mpi) must come before Ipopt's libdmumps_seq (through optim), whose dummy
# MPI_Comm_rank otherwise makes every rank rank 0 of 1 (design/CMakeLists.txt).
target_link_libraries(wedgeshift PRIVATE wedgeshift_io wedgeshift_calib CLI11::CLI11
                      wedgeshift_studies_mpi wedgeshift_studies_nested wedgeshift_optim
                      wedgeshift_design_mpi)
target_compile_options(wedgeshift PRIVATE -Wall -Wextra)
# `wedgeshift paper` finds the source tree's data/ from any working directory (issue 20 §6).
target_compile_definitions(wedgeshift PRIVATE WEDGESHIFT_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
install(TARGETS wedgeshift RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
