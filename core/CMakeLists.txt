# wedgeshift_core: the physics and the simulator. Depends on Eigen and SUNDIALS (CVODES) only.
# Sources are picked up by sub-folder (common, clutch, actuator, powertrain, sim): one concern
# per file pair.
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(wedgeshift_core STATIC ${CORE_SOURCES})
target_link_libraries(wedgeshift_core PUBLIC Eigen3::Eigen PRIVATE SUNDIALS::cvodes)
target_compile_options(wedgeshift_core PRIVATE -Wall -Wextra)
wedgeshift_install_library(wedgeshift_core core)  # include root, install, wedgeshift::core
