#include "core/common/parameter_path.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace wedgeshift {

std::vector<std::string> SplitParameterPath(const std::string& path) {
  std::vector<std::string> segs;
  const auto bad = [&path](const std::string& why) {
    return InputError("invalid parameter path '" + path + "': " + why +
                      " (write e.g. actuator.alpha_deg, clutches[1].mu or clutches.CB26.mu)");
  };
  if (path.empty()) throw bad("empty");
  std::size_t i = 0;
  const std::size_t n = path.size();
  while (i < n) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) throw bad("'[' without ']'");
      const std::string index = path.substr(i + 1, close - i - 1);
      if (index.empty()) throw bad("empty []");
      segs.push_back(index);
      i = close + 1;
    } else {
      std::size_t end = i;
      while (end < n && path[end] != '.' && path[end] != '[' && path[end] != ']') ++end;
      if (end < n && path[end] == ']') throw bad("']' without '['");
      if (end == i) throw bad("empty element");
      segs.push_back(path.substr(i, end - i));
      i = end;
    }
    if (i < n) {
      if (path[i] == '.') {
        ++i;
        if (i == n) throw bad("ends with '.'");
      } else if (path[i] != '[') {
        throw bad("unexpected '" + std::string(1, path[i]) + "'");
      }
    }
  }
  return segs;
}

std::string JoinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::string IndexKey(const std::string& prefix, std::size_t index) {
  return prefix + "[" + std::to_string(index) + "]";
}

bool ParseIndex(const std::string& s, std::size_t* index) {
  if (s.empty() || s.size() > 9) return false;
  std::size_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::size_t>(c - '0');
  }
  *index = v;
  return true;
}

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t sub = diag + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, sub});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string NearestName(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = 0;
  for (const std::string& c : candidates) {
    if (c == word) continue;
    const std::size_t d = EditDistance(word, c);
    if (best.empty() || d < best_d) {
      best = c;
      best_d = d;
    }
  }
  // A typo: a few edits, and not most of the word (else "x" would "mean" every short key).
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  if (best.empty() || best_d > limit || best_d >= std::max(word.size(), best.size())) return "";
  return best;
}

std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string n = NearestName(word, candidates);
  return n.empty() ? std::string() : " (did you mean " + n + "?)";
}

std::string JoinList(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) out += (i ? ", " : "") + words[i];
  return out;
}

std::string FormatNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string FormatRounded(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

namespace {
bool IsUnitToken(const std::string& t) {
  static const char* const kUnits[] = {
      "deg", "rad", "rpm", "pct", "percent", "mm", "m", "um", "km", "s", "ms", "us", "min", "h",
      "A", "mA", "V", "mV", "N", "kN", "Nm", "Nmm", "kgm2", "gm2", "kg", "g", "bar", "mbar",
      "Pa", "kPa", "MPa", "Ohm", "ohm", "mOhm", "H", "mH", "uH", "W", "kW", "J", "kJ", "kmh",
      "Hz", "K", "degC", "C", "Wb", "Vs", "Ns", "Nms", "s2", "m2", "mm2", "m3", "rad2", "Nm2"};
  for (const char* u : kUnits)
    if (t == u) return true;
  return false;
}
}  // namespace

std::string UnitOfKey(const std::string& key) {
  std::vector<std::string> t;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= key.size(); ++i)
    if (i == key.size() || key[i] == '_') {
      t.push_back(key.substr(start, i - start));
      start = i + 1;
    }
  const std::size_t n = t.size();
  if (n < 2 || !IsUnitToken(t[n - 1])) return "";
  if (n == 2 && t[0] == "mu") return "";  // μ_s: the static coefficient, not per second
  std::string unit = t[n - 1] == "pct" ? "%" : t[n - 1];
  const bool per_time = t[n - 1] == "s" || t[n - 1] == "s2";
  // Keep at least one leading token: it is the symbol (J_m_kgm2 -> kgm2, not m_kgm2).
  std::size_t i = n - 1;
  if (per_time && i >= 2 && (t[i - 1] == "rad" || t[i - 1] == "m" || t[i - 1] == "rpm" ||
                             t[i - 1] == "deg" || t[i - 1] == "mm" || t[i - 1] == "N" ||
                             t[i - 1] == "Nm" || t[i - 1] == "A")) {
    unit = t[i - 1] + "/" + unit;  // slip_rad_s -> rad/s
    i -= 1;
  }
  while (i >= 3 && t[i - 1] == "per" && IsUnitToken(t[i - 2])) {
    unit = t[i - 2] + "/" + unit;  // k_wp_N_per_m -> N/m
    i -= 2;
  }
  return unit;
}

std::string RangeText(double min, double max, const std::string& unit) {
  std::string s = "[" + FormatNumber(min) + ", " + FormatNumber(max) + "]";
  if (!unit.empty()) s += (unit == "%" ? "" : " ") + unit;
  return s;
}

double ToKeyUnits(double si, double to_si) {
  const double y0 = si / to_si;
  if (to_si == 1.0 || !std::isfinite(y0)) return y0;
  // Several key-unit doubles can map onto si; prefer the one a person typed (9.5, not
  // 9.5000000000000018), i.e. y0 rounded to 15 digits, if it maps back exactly.
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", y0);
  const double typed = std::strtod(buf, nullptr);
  if (typed * to_si == si) return typed;
  if (y0 * to_si == si) return y0;
  double up = y0, down = y0;
  for (int k = 0; k < 4; ++k) {
    up = std::nextafter(up, HUGE_VAL);
    if (up * to_si == si) return up;
    down = std::nextafter(down, -HUGE_VAL);
    if (down * to_si == si) return down;
  }
  return y0;
}

std::string FieldWhere(const std::string& where, const std::string& key) {
  if (where.empty()) return key;
  if (where.find(": ") != std::string::npos) return where + "." + key;
  // A bare key path ("bench.actuator", from a check run outside the YAML reader) continues
  // with '.'; a file ("x.yaml", "x.yaml (for powertrain.gearbox)") gets ": ".
  const auto ends = [&](const char* tail) {
    const std::string t(tail);
    return where.size() > t.size() && where.compare(where.size() - t.size(), t.size(), t) == 0;
  };
  const bool file = ends(".yaml") || ends(".yml") || where.find_first_of(" /") != std::string::npos;
  return file ? where + ": " + key : where + "." + key;
}

void ParameterRef::SetInKeyUnits(double v) const {
  if (!(v >= min && v <= max)) {
    throw InputError(path + ": " + FormatNumber(v) + " is out of range " +
                     RangeText(min, max, unit) + (doc.empty() ? "" : " (" + doc + ")"));
  }
  *value = v * to_si;
}

namespace parameter_path_internal {

void ThrowUnresolved(const std::string& path, const std::string& problem,
                     const std::vector<std::string>& candidates) {
  if (!problem.empty()) throw InputError("parameter '" + path + "' " + problem);
  std::string msg = "unknown parameter '" + path + "'" + DidYouMean(path, candidates);
  if (msg.find("did you mean") == std::string::npos && !candidates.empty()) {
    // No close match: name what exists at the top level instead.
    std::vector<std::string> tops;
    for (const std::string& c : candidates) {
      const std::string top = c.substr(0, c.find_first_of(".["));
      if (std::find(tops.begin(), tops.end(), top) == tops.end()) tops.push_back(top);
    }
    msg += "; parameters start with one of: " + JoinList(tops);
  }
  throw InputError(msg);
}

}  // namespace parameter_path_internal

}  // namespace wedgeshift
