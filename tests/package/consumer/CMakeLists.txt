# A project outside wedgeshift that uses the installed package (tests/package/package_test.cmake
# configures it with CMAKE_PREFIX_PATH=<install prefix>). Everything it needs comes from
# find_package: the include root, the static libraries and their dependencies (CVODES, yaml-cpp,
# nlohmann_json).
cmake_minimum_required(VERSION 3.22)
project(wedgeshift_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(wedgeshift 0.1 CONFIG REQUIRED)

add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE wedgeshift::io)
# Every other installed library must resolve its dependencies too (linked, not used).
foreach(lib studies studies_mpi optim calib design design_mpi)
  if(TARGET wedgeshift::${lib})
    target_link_libraries(consumer PRIVATE wedgeshift::${lib})
  endif()
endforeach()
