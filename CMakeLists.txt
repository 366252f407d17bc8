cmake_minimum_required(VERSION 3.22)
project(wedgeshift VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(WEDGESHIFT_BUILD_TESTS "Build the unit tests" ON)
option(WEDGESHIFT_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
include(cmake/sanitize.cmake)  # WEDGESHIFT_SANITIZE, WEDGESHIFT_FUZZ (.ci/sanitize, .ci/fuzz)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED CONFIG COMPONENTS cvodes)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# cmake --install: libraries, headers, the executable, the wedgeshift CMake package.
include(cmake/WedgeshiftInstall.cmake)

# Libraries, one per top-level folder, in dependency order (nothing includes or links upwards;
# .ci/layering checks it): core (Eigen + SUNDIALS) → io (files) → optim, calib → studies →
# design → app (the command-line tool), python.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(optim)
add_subdirectory(calib)
add_subdirectory(studies)
add_subdirectory(design)
add_subdirectory(app)

# The scenarios and their component files, for installed users (share/wedgeshift/data).
install(DIRECTORY data DESTINATION ${CMAKE_INSTALL_DATADIR}/wedgeshift)
# The Python module (WEDGESHIFT_BUILD_PYTHON, ON when pybind11 is found), after the libraries.
add_subdirectory(python)

if(WEDGESHIFT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WEDGESHIFT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# After the last library (they register themselves with wedgeshift_install_library).
wedgeshift_install_package()
