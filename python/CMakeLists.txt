# The `wedgeshift` Python module (pybind11). ON when pybind11 and the Python headers are found.
# Python is Debian's /usr/bin/python3 (pyenv's python on PATH has no numpy/pybind11 headers,
# TOOLCHAIN.md), chosen before pybind11 so that pybind11 uses FindPython.
if(EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
endif()
find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.10 QUIET CONFIG)
endif()
option(WEDGESHIFT_BUILD_PYTHON "Build the wedgeshift Python module" ${pybind11_FOUND})
if(NOT WEDGESHIFT_BUILD_PYTHON)
  return()
endif()
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "WEDGESHIFT_BUILD_PYTHON needs pybind11-dev and python3-dev")
endif()

# NO_EXTRAS: no LTO/strip (a quicker link; the work is in the static libraries anyway).
pybind11_add_module(wedgeshift_python MODULE NO_EXTRAS module.cc bind_errors.cc bind_sim.cc)
target_link_libraries(wedgeshift_python PRIVATE wedgeshift_io)
target_compile_options(wedgeshift_python PRIVATE -Wall -Wextra)
set_target_properties(wedgeshift_python PROPERTIES OUTPUT_NAME wedgeshift
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# One block per library binding (python/bind_<library>.cc, called from module.cc):
if(TARGET wedgeshift_studies)
  target_sources(wedgeshift_python PRIVATE bind_studies.cc)
  target_link_libraries(wedgeshift_python PRIVATE wedgeshift_studies)
  target_compile_definitions(wedgeshift_python PRIVATE WEDGESHIFT_HAVE_STUDIES)
endif()
if(TARGET wedgeshift_calib)
  target_sources(wedgeshift_python PRIVATE bind_calib.cc)
  target_link_libraries(wedgeshift_python PRIVATE wedgeshift_calib)
  target_compile_definitions(wedgeshift_python PRIVATE WEDGESHIFT_HAVE_CALIB)
endif()
# optimise: RunShiftOptimisation (optim/optimise_job.h), the call the CLI makes; the module
# compiles no app/ source.
if(TARGET wedgeshift_optim)
  target_sources(wedgeshift_python PRIVATE bind_optim.cc)
  target_link_libraries(wedgeshift_python PRIVATE wedgeshift_optim)
  target_compile_definitions(wedgeshift_python PRIVATE WEDGESHIFT_HAVE_OPTIM)
endif()
# Installed next to the Python of the prefix: <prefix>/lib/python3/dist-packages.
install(TARGETS wedgeshift_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
