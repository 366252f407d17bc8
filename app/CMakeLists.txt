# wedgeshift_io: strict YAML configs, overrides, CSV; wedgeshift: the command-line tool.
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cc)
add_library(wedgeshift_io STATIC ${IO_SOURCES})
target_link_libraries(wedgeshift_io PUBLIC wedgeshift_core yaml-cpp nlohmann_json::nlohmann_json)
target_compile_options(wedgeshift_io PRIVATE -Wall -Wextra)
wedgeshift_install_library(wedgeshift_io io HEADERS app/io)

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(wedgeshift ${CLI_SOURCES})
target_link_libraries(wedgeshift PRIVATE wedgeshift_io CLI11::CLI11)
target_compile_options(wedgeshift PRIVATE -Wall -Wextra)
install(TARGETS wedgeshift RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
