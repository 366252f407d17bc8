#pragma once
// Small helpers of the files the commands write (summary.json, report.html, CSV text): one
// place for what each command used to spell out again.
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

namespace wedgeshift {

// Writes `text` to `path` (replacing it). Throws InputError "<path>: cannot write" or
// "<path>: error while writing".
void WriteTextFile(const std::string& path, const std::string& text);

// `s` safe inside HTML text and attribute values (& < > " ').
std::string HtmlEscape(const std::string& s);

// JSON has no NaN or infinity: a value that is not finite is written as null.
template <class Json = nlohmann::json>
Json JsonNumber(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

}  // namespace wedgeshift
