# wedgeshift_calib: fits of model parameters to bench and dyno logs (Ceres). Only fit.cc
# includes Ceres (its headers are heavy); the rest is logs, mapping, problem files and outputs.
find_package(Ceres 2.1 REQUIRED CONFIG)
find_package(Threads REQUIRED)
file(GLOB CALIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(wedgeshift_calib STATIC ${CALIB_SOURCES})
wedgeshift_install_library(wedgeshift_calib calib)  # include root, install, wedgeshift::calib
target_link_libraries(wedgeshift_calib PUBLIC wedgeshift_io wedgeshift_core Threads::Threads
                                       PRIVATE Ceres::ceres)
target_compile_options(wedgeshift_calib PRIVATE -Wall -Wextra)
