# The installed CMake package: `cmake --install build --prefix P` puts the libraries in P/lib,
# their headers in P/include/wedgeshift (the #include paths stay "core/...", "io/...") and
# P/lib/cmake/wedgeshift/wedgeshiftConfig.cmake, so that another project does
#
#   find_package(wedgeshift CONFIG REQUIRED)       # with CMAKE_PREFIX_PATH=P
#   target_link_libraries(rig PRIVATE wedgeshift::io)
#
# A library joins the package with one line in its own CMakeLists.txt:
#
#   wedgeshift_install_library(wedgeshift_optim optim)        # -> wedgeshift::optim
#
# (headers: the library's folder, e.g. optim/; pass HEADERS <folder> when they live elsewhere).
# Its third-party dependencies are found again in the consumer by cmake/wedgeshiftConfig.cmake.in
# (one if() block per library, keyed on the alias). The top-level CMakeLists.txt calls
# wedgeshift_install_package() once, after the last library.
include_guard(GLOBAL)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(WEDGESHIFT_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}/wedgeshift")
set(WEDGESHIFT_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/wedgeshift")

# The include root: the repository while building, P/include/wedgeshift once installed.
function(wedgeshift_include_root target)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${WEDGESHIFT_INSTALL_INCLUDEDIR}>)
endfunction()

# wedgeshift_install_library(<target> <alias> [HEADERS <folder relative to the repository>]
#                            [NO_HEADERS])   (NO_HEADERS: another library installs them)
function(wedgeshift_install_library target alias)
  cmake_parse_arguments(ARG "NO_HEADERS" "HEADERS" "" ${ARGN})
  if(NOT ARG_HEADERS)
    get_target_property(src ${target} SOURCE_DIR)
    file(RELATIVE_PATH ARG_HEADERS "${PROJECT_SOURCE_DIR}" "${src}")
  endif()
  wedgeshift_include_root(${target})
  # Static and PIC: consumers may link them into shared libraries (the Python module does).
  # A static library's PRIVATE dependencies (core's SUNDIALS::cvodes) are exported as
  # $<LINK_ONLY:...>, so the config file must find them too.
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${alias})
  add_library(wedgeshift::${alias} ALIAS ${target})
  install(TARGETS ${target} EXPORT wedgeshiftTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${WEDGESHIFT_INSTALL_INCLUDEDIR})
  if(NOT ARG_NO_HEADERS)
    get_filename_component(parent "${ARG_HEADERS}" DIRECTORY)
    install(DIRECTORY "${PROJECT_SOURCE_DIR}/${ARG_HEADERS}"
      DESTINATION "${WEDGESHIFT_INSTALL_INCLUDEDIR}/${parent}"
      FILES_MATCHING PATTERN "*.h")
  endif()
  set_property(GLOBAL APPEND PROPERTY WEDGESHIFT_INSTALLED_LIBRARIES ${alias})
endfunction()

# Once, at the end of the top-level CMakeLists.txt: the export set, the config and version files.
function(wedgeshift_install_package)
  get_property(WEDGESHIFT_LIBRARIES GLOBAL PROPERTY WEDGESHIFT_INSTALLED_LIBRARIES)
  install(EXPORT wedgeshiftTargets NAMESPACE wedgeshift::
    FILE wedgeshiftTargets.cmake DESTINATION ${WEDGESHIFT_INSTALL_CMAKEDIR})
  configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/wedgeshiftConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/wedgeshiftConfig.cmake"
    INSTALL_DESTINATION ${WEDGESHIFT_INSTALL_CMAKEDIR})
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/wedgeshiftConfigVersion.cmake"
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/wedgeshiftConfig.cmake"
    "${PROJECT_BINARY_DIR}/wedgeshiftConfigVersion.cmake"
    DESTINATION ${WEDGESHIFT_INSTALL_CMAKEDIR})
endfunction()
