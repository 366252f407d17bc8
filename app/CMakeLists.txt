# wedgeshift_io: strict YAML configs, overrides, CSV, SQLite stores; wedgeshift: the command-line tool.
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cc)
# The report's charts: dygraphs (Debian libjs-dygraphs) and io/report_charts.js, embedded at build
# time so that a report opens offline; without the package, reports keep their SVG only.
find_path(WEDGESHIFT_DYGRAPHS_DIR dygraph.min.js PATHS /usr/share/javascript/dygraphs NO_DEFAULT_PATH)
set(dygraphs_js "")
set(dygraphs_css "")
set(dygraphs_sync "")
if(WEDGESHIFT_DYGRAPHS_DIR)
  set(dygraphs_js ${WEDGESHIFT_DYGRAPHS_DIR}/dygraph.min.js)
  set(dygraphs_css ${WEDGESHIFT_DYGRAPHS_DIR}/dygraph.min.css)
  set(dygraphs_sync ${WEDGESHIFT_DYGRAPHS_DIR}/extras/synchronizer.js)
else()
  message(WARNING "libjs-dygraphs not found: HTML reports will have static SVG charts only")
endif()
set(report_scripts_cc ${CMAKE_CURRENT_BINARY_DIR}/generated/report_scripts.cc)
add_custom_command(OUTPUT ${report_scripts_cc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${report_scripts_cc} -DNAMESPACE=wedgeshift::report_scripts
          "-DINPUTS=kDygraphsJs=${dygraphs_js}|kDygraphsCss=${dygraphs_css}|kSynchronizerJs=${dygraphs_sync}|kChartsJs=${CMAKE_CURRENT_SOURCE_DIR}/io/report_charts.js"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake ${CMAKE_CURRENT_SOURCE_DIR}/io/report_charts.js
          ${dygraphs_js} ${dygraphs_css} ${dygraphs_sync}
  COMMENT "Embedding the report scripts (dygraphs, report_charts.js)" VERBATIM)
add_library(wedgeshift_io STATIC ${IO_SOURCES} ${report_scripts_cc})
# SQLite: the stores of long jobs (io/sqlite_store.h, used by studies/ and optim/design/).
find_package(SQLite3 REQUIRED)
target_link_libraries(wedgeshift_io PUBLIC wedgeshift_core yaml-cpp nlohmann_json::nlohmann_json
                      PRIVATE SQLite::SQLite3)
target_compile_options(wedgeshift_io PRIVATE -Wall -Wextra)
wedgeshift_install_library(wedgeshift_io io HEADERS app/io)

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(wedgeshift ${CLI_SOURCES})
target_link_libraries(wedgeshift PRIVATE wedgeshift_io wedgeshift_calib CLI11::CLI11)
target_compile_options(wedgeshift PRIVATE -Wall -Wextra)
# `wedgeshift paper` finds the source tree's data/ from any working directory (issue 20 §6).
target_compile_definitions(wedgeshift PRIVATE WEDGESHIFT_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
install(TARGETS wedgeshift RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
