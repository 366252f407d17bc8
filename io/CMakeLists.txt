# wedgeshift_io: strict YAML configs, overrides, CSV, SQLite stores, run folders, reports: the one
# library below everything that reads or writes files (core → io → optim, calib → studies → design → app).
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
# The report's charts: dygraphs (Debian libjs-dygraphs) and report_charts.js, embedded at build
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
          "-DINPUTS=kDygraphsJs=${dygraphs_js}|kDygraphsCss=${dygraphs_css}|kSynchronizerJs=${dygraphs_sync}|kChartsJs=${CMAKE_CURRENT_SOURCE_DIR}/report_charts.js"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake ${CMAKE_CURRENT_SOURCE_DIR}/report_charts.js
          ${dygraphs_js} ${dygraphs_css} ${dygraphs_sync}
  COMMENT "Embedding the report scripts (dygraphs, report_charts.js)" VERBATIM)
add_library(wedgeshift_io STATIC ${IO_SOURCES} ${report_scripts_cc})
# SQLite: the stores of long jobs (sqlite_store.h, used by studies/ and design/).
find_package(SQLite3 REQUIRED)
target_link_libraries(wedgeshift_io PUBLIC wedgeshift_core yaml-cpp nlohmann_json::nlohmann_json
                      PRIVATE SQLite::SQLite3)
target_compile_options(wedgeshift_io PRIVATE -Wall -Wextra)
wedgeshift_install_library(wedgeshift_io io)

