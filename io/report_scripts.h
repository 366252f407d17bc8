#pragma once
// Scripts and styles the HTML report inlines so that it opens offline: dygraphs (Debian
// libjs-dygraphs: dygraph.min.js, dygraph.min.css, extras/synchronizer.js) and the report's own
// io/report_charts.js, embedded at build time by cmake/EmbedText.cmake (app/CMakeLists.txt).
// Built without libjs-dygraphs, the dygraphs texts are empty and reports keep the SVG only.
namespace wedgeshift::report_scripts {

extern const char kDygraphsJs[];
extern const char kDygraphsCss[];
extern const char kSynchronizerJs[];
extern const char kChartsJs[];

inline bool HaveDygraphs() { return kDygraphsJs[0] != '\0'; }

}  // namespace wedgeshift::report_scripts
