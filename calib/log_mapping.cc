#include "calib/log_mapping.h"

#include <cmath>

#include <yaml-cpp/yaml.h>

#include "calib/log_table.h"
#include "calib/yaml_util.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

namespace {

ColumnMap ReadColumnMap(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap())
    throw InputError(where + ": expected {column: <log column>, scale: <factor>, offset: "
                             "<value>} (scale and offset optional)");
  CheckKeys(n, where, {"column", "scale", "offset"});
  ColumnMap m;
  m.column = ReadText(n, "column", where);
  if (n["scale"]) m.scale = ReadNumber(n, "scale", where, -1e12, 1e12);
  if (n["offset"]) m.offset = ReadNumber(n, "offset", where, -1e12, 1e12);
  if (m.scale == 0.0) throw InputError(where + ".scale: must not be 0");
  return m;
}

std::string Fmt(double v) { return FormatRounded(v); }

}  // namespace

const ColumnMap* LogMapping::Find(const std::string& signal) const {
  for (const auto& s : signals)
    if (s.first == signal) return &s.second;
  return nullptr;
}

LogMapping LoadLogMapping(const std::string& path) {
  const YAML::Node doc = LoadYamlDoc(path);
  if (!doc.IsMap()) throw InputError(path + ": expected a map with keys time and signals");
  CheckKeys(doc, path, {"time", "signals"});
  LogMapping m;
  m.file = path;
  if (!doc["time"]) throw InputError(path + ": time: missing; map the log's time column");
  m.time = ReadColumnMap(doc["time"], path + ": time");
  const YAML::Node sig = doc["signals"];
  if (!sig || !sig.IsMap() || sig.size() == 0)
    throw InputError(path + ": signals: expected a map of model signal -> {column, scale, "
                            "offset}, e.g. current_A: {column: \"Motor_I [mA]\", scale: 1e-3}");
  for (const auto& kv : sig) {
    const std::string name = kv.first.as<std::string>();
    if (m.Find(name)) throw InputError(path + ": signals." + name + ": mapped twice");
    m.signals.push_back({name, ReadColumnMap(kv.second, path + ": signals." + name)});
  }
  return m;
}

const LogSignal& MappedLog::Signal(const std::string& name) const {
  for (const LogSignal& s : signals)
    if (s.name == name) return s;
  throw InputError(file + ": signal '" + name + "' was not loaded");
}

MappedLog LoadMappedLog(const std::string& log_file, const LogMapping& mapping,
                        const std::vector<std::string>& wanted) {
  std::vector<std::string> mapped;
  for (const auto& s : mapping.signals) mapped.push_back(s.first);
  for (const std::string& w : wanted)
    if (!mapping.Find(w))
      throw InputError(mapping.file + ": signals: no entry for '" + w + "', which the fit uses" +
                       DidYouMean(w, mapped) + "; mapped: " + JoinList(mapped));
  const LogTable t = ReadLogTable(log_file);
  MappedLog log;
  log.file = log_file;
  const std::size_t tc =
      t.ColumnIndex(mapping.time.column, " (the time column in " + mapping.file + ")");
  log.time = t.ParseColumn(tc);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    double& v = log.time[r];
    if (std::isnan(v))
      throw InputError(t.Where(tc, r) + ": empty time stamp; every row needs its time");
    v = v * mapping.time.scale + mapping.time.offset;
    if (r > 0 && !(v > log.time[r - 1])) {
      const bool dup = v == log.time[r - 1];
      throw InputError(t.Where(tc, r) + ": time " + Fmt(v) + " s " +
                       (dup ? "repeats the previous row" : "goes back from " +
                                                               Fmt(log.time[r - 1]) + " s") +
                       "; time stamps must strictly increase");
    }
  }
  for (const std::string& w : wanted) {
    const ColumnMap& cm = *mapping.Find(w);
    LogSignal s;
    s.name = w;
    s.column = cm.column;
    const std::size_t c =
        t.ColumnIndex(cm.column, " (mapped to " + w + " in " + mapping.file + ")");
    s.value = t.ParseColumn(c);
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t r = 0; r < s.value.size(); ++r) {
      double& v = s.value[r];
      if (std::isnan(v)) {
        ++s.missing;
        if (!s.gaps.empty() && s.gaps.back().row1 == int(r))  // row1 is 1-based: previous row
          s.gaps.back() = {s.gaps.back().t0, log.time[r], s.gaps.back().row0, int(r) + 1};
        else
          s.gaps.push_back({log.time[r], log.time[r], int(r) + 1, int(r) + 1});
        continue;
      }
      v = v * cm.scale + cm.offset;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    const std::string who = log_file + ": column '" + cm.column + "' (" + w + ")";
    if (s.missing == s.value.size()) {
      s.dead = true;
      s.dead_note = who + ": dead sensor, every cell is missing";
    } else if (lo == hi) {
      s.dead = true;
      s.dead_note = who + ": dead sensor, constant " + Fmt(lo) + " over " +
                    std::to_string(s.value.size() - s.missing) + " samples";
    } else if (s.missing > 0) {
      std::string g;
      for (std::size_t i = 0; i < s.gaps.size() && i < 3; ++i)
        g += (i ? ", " : "") + std::string("rows ") + std::to_string(s.gaps[i].row0) + "-" +
             std::to_string(s.gaps[i].row1) + " (" + Fmt(s.gaps[i].t0) + "-" +
             Fmt(s.gaps[i].t1) + " s)";
      if (s.gaps.size() > 3) g += ", ... (" + std::to_string(s.gaps.size()) + " gaps)";
      log.warnings.push_back(who + ": " + std::to_string(s.missing) +
                             " missing cells masked: " + g);
    }
    log.signals.push_back(std::move(s));
  }
  // One sample is no time series: said here, about the log (every signal would otherwise be a
  // "dead sensor" and the fit file blamed for having nothing to fit).
  if (t.rows() < 2)
    throw InputError(log_file + ": the log has one data row (line " + std::to_string(t.lines[0]) +
                     "); a log needs at least 2 samples");
  return log;
}

}  // namespace wedgeshift
