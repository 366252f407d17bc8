# wedgeshift_design: actuator design optimisation (issue 10): design problem files, the nested
# robust calibration per shift (optim/), the SQLite store of evaluated designs, NLopt outer
# stages and the epsilon-constraint Pareto sweep. Depends on optim + studies + core + io.
find_package(SQLite3 REQUIRED)
find_package(NLopt 2.7 REQUIRED CONFIG
             PATHS /usr/lib/x86_64-linux-gnu/cmake/nlopt_cxx NO_DEFAULT_PATH)
find_package(Threads REQUIRED)
file(GLOB DESIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(wedgeshift_design STATIC ${DESIGN_SOURCES})
target_include_directories(wedgeshift_design PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(wedgeshift_design PUBLIC wedgeshift_optim wedgeshift_studies wedgeshift_io
                      wedgeshift_core PRIVATE NLopt::nlopt_cxx SQLite::SQLite3 Threads::Threads)
target_compile_options(wedgeshift_design PRIVATE -Wall -Wextra)
# The `design` subcommand (app/cli/design_command.cc).
target_link_libraries(wedgeshift PRIVATE wedgeshift_design)
