#include "calib/synth_log.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <yaml-cpp/yaml.h>

#include "io/input_file.h"
#include "io/overrides.h"
#include "io/scenario_file.h"
#include "calib/resample.h"
#include "calib/yaml_util.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"
#include "core/sim/simulate.h"

namespace wedgeshift {

namespace {

struct SynthColumn {
  std::string signal, column;
  double scale = 1.0, sigma = 0.0, offset = 0.0, resolution = 0.0;
  bool spikes = false;
};

std::string Num(double v, bool decimal_comma) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
  std::string s(buf, r.ptr);
  if (decimal_comma)
    for (char& c : s)
      if (c == '.') c = ',';
  return s;
}

std::string Quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string YamlQuote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

}  // namespace

SynthLogSummary WriteSynthLogs(const std::string& spec_file, const std::string& out_dir) {
  const YAML::Node doc = LoadYamlDoc(spec_file);
  const std::string& f = spec_file;
  if (!doc.IsMap()) throw InputError(f + ": expected a map (a synth-log spec)");
  CheckKeys(doc, f, {"scenario", "truth", "seed", "sample_rate_Hz", "jitter_s", "spike_fraction",
                     "spike_size", "spike_sign", "separator", "mapping", "time", "columns", "logs"});
  const std::string scenario = RelativeTo(f, ReadText(doc, "scenario", f));
  if (const std::string why = InputFileProblem(scenario, "a scenario file", kMaxConfigFileBytes);
      !why.empty())
    throw InputError(f + ": scenario: " + why + ": '" + scenario + "'");
  const int seed = ReadIntOr(doc, "seed", f, 0, 2000000000, 1);
  const double rate = ReadNumberOr(doc, "sample_rate_Hz", f, 1.0, 1e5, 1000.0);
  const double jitter = ReadNumberOr(doc, "jitter_s", f, 0.0, 1.0, 0.0);
  if (jitter * rate > 0.2)
    throw InputError(f + ": jitter_s: " + FormatNumber(jitter) + " s is too large for " +
                     FormatNumber(rate) + " Hz; at most 0.2 of the sample interval");
  const double spike_fraction = ReadNumberOr(doc, "spike_fraction", f, 0.0, 0.5, 0.0);
  const double spike_size = ReadNumberOr(doc, "spike_size", f, 0.0, 1e6, 10.0);
  const std::string spike_sign = ReadTextOr(doc, "spike_sign", f, "both");
  if (spike_sign != "both" && spike_sign != "positive")
    throw InputError(f + ": spike_sign: '" + spike_sign + "'; allowed: both, positive");
  const std::string sep = ReadTextOr(doc, "separator", f, ";");
  if (sep != ";" && sep != ",")
    throw InputError(f + ": separator: '" + sep + "'; allowed: \";\" (decimal commas) or \",\"");
  const bool comma = sep == ";";
  const std::string mapping_name = ReadTextOr(doc, "mapping", f, "mapping.yaml");
  CheckPlainFileName(mapping_name, KeyWhere(f, "mapping"));
  Overrides truth;
  if (doc["truth"]) {
    if (!doc["truth"].IsMap()) throw InputError(f + ": truth: expected a map of dotted names to values");
    for (const auto& kv : doc["truth"]) {
      YAML::Emitter e;
      e << YAML::Flow << kv.second;
      truth.Set(kv.first.as<std::string>(), std::string(e.c_str()));
    }
  }
  if (!doc["time"]) throw InputError(f + ": time: missing; e.g. {column: \"Zeit [ms]\", scale: 1e-3}");
  CheckKeys(doc["time"], KeyWhere(f, "time"), {"column", "scale"});
  const std::string time_col = ReadText(doc["time"], "column", KeyWhere(f, "time"));
  const double time_scale = ReadNumberOr(doc["time"], "scale", KeyWhere(f, "time"), 1e-12, 1e12, 1.0);

  std::vector<SynthColumn> cols;
  const YAML::Node cn = doc["columns"];
  if (!cn || !cn.IsSequence() || cn.size() == 0)
    throw InputError(f + ": columns: expected a non-empty list of {signal, column, ...}");
  for (std::size_t i = 0; i < cn.size(); ++i) {
    const std::string w = KeyWhere(f, "columns[" + std::to_string(i) + "]");
    CheckKeys(cn[i], w, {"signal", "column", "scale", "sigma", "offset", "resolution", "spikes"});
    SynthColumn c;
    c.signal = ReadText(cn[i], "signal", w);
    c.column = ReadText(cn[i], "column", w);
    c.scale = ReadNumberOr(cn[i], "scale", w, -1e12, 1e12, 1.0);
    if (c.scale == 0) throw InputError(KeyWhere(w, "scale") + ": must not be 0");
    c.sigma = ReadNumberOr(cn[i], "sigma", w, 0.0, 1e12, 0.0);
    c.offset = ReadNumberOr(cn[i], "offset", w, -1e12, 1e12, 0.0);
    c.resolution = ReadNumberOr(cn[i], "resolution", w, 0.0, 1e12, 0.0);
    c.spikes = ReadFlagOr(cn[i], "spikes", w, false);
    // Two columns of one name make a log no mapping can read back.
    if (c.column == time_col)
      throw InputError(KeyWhere(w, "column") + ": '" + c.column + "' is the time column's name");
    for (std::size_t j = 0; j < cols.size(); ++j)
      if (cols[j].column == c.column)
        throw InputError(KeyWhere(w, "column") + ": '" + c.column + "' is already columns[" +
                         std::to_string(j) + "].column; each column needs its own name");
    cols.push_back(c);
  }

  SynthLogSummary out;
  const YAML::Node logs = doc["logs"];
  if (!logs || !logs.IsSequence() || logs.size() == 0)
    throw InputError(f + ": logs: expected a non-empty list of {name, t_end_s, set}");
  // Every file name checked before anything is written: inside --out, one file per log.
  {
    std::vector<std::string> names;
    for (std::size_t li = 0; li < logs.size(); ++li) {
      const std::string w = KeyWhere(f, "logs[" + std::to_string(li) + "]");
      const std::string name = ReadText(logs[li], "name", w);
      CheckPlainFileName(name + ".csv", KeyWhere(w, "name"));
      for (std::size_t j = 0; j < names.size(); ++j)
        if (names[j] == name)
          throw InputError(KeyWhere(w, "name") + ": '" + name + "' is already logs[" +
                           std::to_string(j) + "].name; each log needs its own name (the second "
                           "would overwrite the first)");
      if (name + ".csv" == mapping_name)
        throw InputError(KeyWhere(w, "name") + ": '" + name + ".csv' is the mapping file's name");
      names.push_back(name);
    }
  }
  std::error_code mkdir_ec;
  std::filesystem::create_directories(out_dir, mkdir_ec);
  if (mkdir_ec) throw InputError(out_dir + ": cannot create the output folder: " + mkdir_ec.message());
  for (std::size_t li = 0; li < logs.size(); ++li) {
    const std::string w = KeyWhere(f, "logs[" + std::to_string(li) + "]");
    const YAML::Node& ln = logs[li];
    CheckKeys(ln, w, {"name", "set", "t_end_s", "start_s", "gap", "offsets"});
    const std::string name = ReadText(ln, "name", w);
    Overrides ov = truth;
    if (ln["set"]) {
      if (!ln["set"].IsMap()) throw InputError(KeyWhere(w, "set") + ": expected a map");
      for (const auto& kv : ln["set"]) {
        YAML::Emitter e;
        e << YAML::Flow << kv.second;
        ov.Set(kv.first.as<std::string>(), std::string(e.c_str()));
      }
    }
    // This log's own sensor offsets (added to the column's `offset`): each bench run zeroes
    // its sensors differently, which a fit finds as a per_log offset.
    std::vector<double> log_offset(cols.size(), 0.0);
    if (ln["offsets"]) {
      const std::string ow = KeyWhere(w, "offsets");
      if (!ln["offsets"].IsMap())
        throw InputError(ow + ": expected a map of column signals to offsets (signal units)");
      for (const auto& kv : ln["offsets"]) {
        const std::string sig = kv.first.as<std::string>();
        std::size_t c = 0;
        while (c < cols.size() && cols[c].signal != sig) ++c;
        if (c == cols.size())
          throw InputError(KeyWhere(ow, sig) + ": '" + sig + "' is not a column's signal");
        log_offset[c] = ReadNumber(ln["offsets"], sig, ow, -1e12, 1e12);
      }
    }
    Scenario sc;
    try {
      LoadScenarioFile(scenario, &sc, ov);
    } catch (const InputError& e) {
      throw InputError(w + " (scenario with truth and set): " + e.what());
    }
    sc.t_end = ReadNumberOr(ln, "t_end_s", w, 1e-3, 1e4, sc.t_end);
    // The logger may start late (a dyno log of the shift only); the model runs from 0.
    const double start = ReadNumberOr(ln, "start_s", w, 0.0, sc.t_end, 0.0);
    sc.sample_rate = 20.0 * rate;  // fine grid, interpolated at the jittered instants
    const SimulateOutcome r = Simulate(sc);
    if (!r.ok()) throw SimulationError(w + ": the model failed: " + r.error);
    const Trajectory& tr = r.result.trajectory;
    std::vector<double> tt;
    for (const auto& row : tr.rows) tt.push_back(row[0]);
    // Drop repeated time rows (the final row may repeat the last sample).
    std::vector<std::size_t> uniq;
    for (std::size_t i = 0; i < tt.size(); ++i)
      if (uniq.empty() || tt[i] > tt[uniq.back()]) uniq.push_back(i);

    std::mt19937_64 rng(std::uint64_t(seed) * 1000003u + li);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> unif(0.0, 1.0);
    const int k0 = int(std::ceil(start * rate - 1e-9));
    const int n = int(std::floor(sc.t_end * rate + 1e-9)) + 1 - k0;
    std::vector<double> ts(n);
    for (int i = 0; i < n; ++i) {
      const int k = k0 + i;
      double t = k / rate + (i > 0 && i + 1 < n ? jitter * gauss(rng) : 0.0);
      t = std::min(std::max(t, (k - 0.4) / rate), (k + 0.4) / rate);
      ts[i] = std::round(std::max(0.0, std::min(t, sc.t_end)) * 1e7) / 1e7;  // 0.1 µs stamps
    }
    std::vector<std::vector<double>> raw(cols.size());
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const SynthColumn& sc_col = cols[c];
      int col = -1;
      try {
        col = tr.Column(sc_col.signal);
      } catch (const InputError& e) {
        throw InputError(KeyWhere(f, "columns[" + std::to_string(c) + "].signal") + ": " + e.what());
      }
      std::vector<double> t_u, v_u;
      for (std::size_t i : uniq) {
        t_u.push_back(tt[i]);
        v_u.push_back(tr.rows[i][col]);
      }
      const std::vector<double> v = ResampleLinear(t_u, v_u, ts);
      raw[c].resize(n);
      for (int k = 0; k < n; ++k) {
        double y = v[k] + sc_col.offset + log_offset[c] + sc_col.sigma * gauss(rng);
        if (sc_col.spikes && unif(rng) < spike_fraction)
          y += (spike_sign == "positive" || unif(rng) < 0.5 ? 1.0 : -1.0) * spike_size * sc_col.sigma;
        double x = y / sc_col.scale;
        if (sc_col.resolution > 0) x = std::round(x / sc_col.resolution) * sc_col.resolution;
        raw[c][k] = x;
      }
    }
    if (ln["gap"]) {
      const std::string gw = KeyWhere(w, "gap");
      CheckKeys(ln["gap"], gw, {"signal", "start_s", "end_s"});
      const std::string gs = ReadText(ln["gap"], "signal", gw);
      const double g0 = ReadNumber(ln["gap"], "start_s", gw, 0.0, 1e4);
      const double g1 = ReadNumber(ln["gap"], "end_s", gw, 0.0, 1e4);
      if (!(g1 > g0))
        throw InputError(KeyWhere(gw, "end_s") + ": " + FormatNumber(g1) +
                         " s must be after start_s (" + FormatNumber(g0) + " s)");
      bool found = false;
      for (std::size_t c = 0; c < cols.size(); ++c)
        if (cols[c].signal == gs) {
          found = true;
          for (int k = 0; k < n; ++k)
            if (ts[k] >= g0 && ts[k] <= g1) raw[c][k] = std::nan("");
        }
      if (!found) throw InputError(KeyWhere(gw, "signal") + ": '" + gs + "' is not a column's signal");
    }
    const std::string file = (std::filesystem::path(out_dir) / (name + ".csv")).string();
    std::ofstream o(file, std::ios::binary);
    if (!o) throw InputError(file + ": cannot write the log");
    o << Quote(time_col);
    for (const SynthColumn& c : cols) o << sep << Quote(c.column);
    o << "\n";
    for (int k = 0; k < n; ++k) {
      o << Num(ts[k] / time_scale, comma);
      for (std::size_t c = 0; c < cols.size(); ++c) {
        o << sep;
        if (!std::isnan(raw[c][k])) o << Num(raw[c][k], comma);
      }
      o << "\n";
    }
    o.close();
    if (!o) throw InputError(file + ": error while writing the log");
    out.files.push_back(file);
    out.rows.push_back(std::size_t(n));
  }
  const std::string mfile = (std::filesystem::path(out_dir) / mapping_name).string();
  std::ofstream m(mfile);
  m << "# Mapping of the synthetic logs' columns to model signals (written by wedgeshift "
       "synth-log from " << std::filesystem::path(spec_file).filename().string() << ").\n"
    << "# model value = raw x scale + offset. The sensor offsets are NOT here: a fit finds them.\n"
    << "time: {column: " << YamlQuote(time_col) << ", scale: " << FormatNumber(time_scale) << "}\n"
    << "signals:\n";
  for (const SynthColumn& c : cols)
    m << "  " << c.signal << ": {column: " << YamlQuote(c.column) << ", scale: "
      << FormatNumber(c.scale) << "}\n";
  m.close();
  if (!m) throw InputError(mfile + ": cannot write the mapping file");
  out.files.push_back(mfile);
  return out;
}

}  // namespace wedgeshift
