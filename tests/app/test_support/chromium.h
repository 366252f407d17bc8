#pragma once
// Headless Chromium for the report tests (tests/app/report_test.cc, report_charts_test.cc,
// tests/optim/optimise_cli_test.cc): one set of flags (offline, no sandbox: CI runs as root; a
// private profile), --dump-dom of a page, and the checks of a page with interactive charts
// (io/report_charts.js markers: <html data-charts data-default-window data-js-errors>,
// chart <div data-drawn data-ink data-window>).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

#include "tests/app/test_support/cli_text.h"

namespace wedgeshift {
namespace chromium {

inline const std::string kPath = "/usr/bin/chromium";

inline bool Available() { return std::filesystem::exists(kPath); }
inline std::string Missing() {
  return "needs Chromium at /usr/bin/chromium: install the package `chromium` "
         "(e.g. apt-get install -y chromium)";
}

// Flags of every run; `log_console` sends the page's console and errors to stderr.
inline std::string Flags(const std::string& work_dir, bool log_console) {
  return " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
         " --disable-background-networking --disable-component-update --disable-sync" +
         std::string(log_console ? " --enable-logging=stderr --v=0" : "") +
         " --user-data-dir=\"" + work_dir + "/profile\"";
}

struct Page {
  int exit_code = -1;
  std::string dom;  // the DOM after the page's scripts ran
  std::string log;  // Chromium's stderr
};

// `url_suffix` is appended to file://<file> (e.g. "#zoom=0.05,0.12").
inline Page DumpDom(const std::string& file, const std::string& work_dir,
                    const std::string& url_suffix = "", bool log_console = true) {
  const std::string dom = work_dir + "/dom.html", log = work_dir + "/chromium.log";
  const std::string cmd = "timeout 120 " + kPath + Flags(work_dir, log_console) +
                          " --dump-dom \"file://" + file + url_suffix + "\" > \"" + dom +
                          "\" 2> \"" + log + "\"";
  Page p;
  // Two tries: on a loaded machine (ctest -j2 beside other builds) a headless start now and
  // then times out or dumps nothing; a second start has always worked. A page that loads but
  // is wrong fails the checks either way.
  for (int attempt = 0; attempt < 2; ++attempt) {
    p.exit_code = std::system(cmd.c_str());
    p.dom = cli_text::ReadText(dom);
    p.log = cli_text::ReadText(log);
    if (p.exit_code == 0 && p.dom.find("</html>") != std::string::npos) break;
  }
  return p;
}

// Screenshot of `file` to `png`; returns system()'s code (Chromium's output in work_dir).
inline int Screenshot(const std::string& file, const std::string& png, const std::string& work_dir) {
  const std::string cmd = "timeout 120 " + kPath + Flags(work_dir, false) +
                          " --hide-scrollbars --window-size=1200,2000 --screenshot=\"" + png +
                          "\" \"file://" + file + "\" > \"" + work_dir + "/chromium.log\" 2>&1";
  return std::system(cmd.c_str());
}

// The value of attribute `name` in the tag text `<x a="..." ...`, "" when absent.
inline std::string Attr(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t at = tag.find(key);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + key.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

// "a,b" -> {a, b}; {-1, -1} without a comma.
inline std::pair<double, double> Window(const std::string& text) {
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos) return {-1, -1};
  return {std::atof(text.substr(0, comma).c_str()), std::atof(text.substr(comma + 1).c_str())};
}

// The <html ...> tag of the dumped DOM.
inline std::string HtmlTag(const Page& p) {
  const std::size_t at = p.dom.find("<html");
  if (at == std::string::npos) return "";
  return p.dom.substr(at, p.dom.find('>', at) - at);
}

// A chart page loaded cleanly and every one of its `charts` charts drew (series-coloured
// pixels) and shows [t0, t1] (the window the page was zoomed to through #zoom=t0,t1: zooming
// the first chart moved all of them).
// Number of interactive chart containers in a report page's HTML (before the browser runs).
inline std::size_t CountCharts(const std::string& html) {
  std::size_t charts = 0;
  for (std::size_t at = html.find("class=\"chart\" id=\"chart-"); at != std::string::npos;
       at = html.find("class=\"chart\" id=\"chart-", at + 1))
    ++charts;
  return charts;
}

inline void ExpectChartsDrawnAndZoomed(const Page& p, std::size_t charts, double t0, double t1) {
  ASSERT_EQ(p.exit_code, 0) << p.log;
  EXPECT_EQ(p.log.find("Uncaught"), std::string::npos) << p.log;
  EXPECT_EQ(p.log.find(":CONSOLE("), std::string::npos) << p.log;
  const std::string html = HtmlTag(p);
  ASSERT_FALSE(html.empty()) << p.dom.substr(0, 500);
  EXPECT_EQ(Attr(html, "data-js-errors"), "") << html;
  EXPECT_NE(Attr(html, "class").find("charts"), std::string::npos) << html;
  EXPECT_EQ(Attr(html, "data-charts"), std::to_string(charts)) << html;
  for (std::size_t k = 0; k < charts; ++k) {
    const std::string id = "id=\"chart-" + std::to_string(k) + "\"";
    const std::size_t at = p.dom.find(id);
    ASSERT_NE(at, std::string::npos) << id;
    const std::size_t open = p.dom.rfind('<', at);
    const std::string tag = p.dom.substr(open, p.dom.find('>', at) - open);
    EXPECT_EQ(Attr(tag, "data-drawn"), "1") << tag;
    EXPECT_GT(std::atoi(Attr(tag, "data-ink").c_str()), 50) << "chart " << k << " is blank: " << tag;
    const auto w = Window(Attr(tag, "data-window"));
    EXPECT_NEAR(w.first, t0, 1e-9) << "chart " << k << " did not follow the zoom: " << tag;
    EXPECT_NEAR(w.second, t1, 1e-9) << tag;
  }
}

}  // namespace chromium
}  // namespace wedgeshift
