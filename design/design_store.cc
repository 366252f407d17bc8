#include "design/design_store.h"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "io/output_files.h"
#include "core/common/error.h"

namespace wedgeshift {
namespace {

using nlohmann::json;

// JSON has no NaN/inf: they are written as null and read back as NaN (inf only arises for a
// self-locking-free margin, which the engine never stores as inf).
json Num(double v) { return JsonNumber(v); }
double Get(const json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}
json Vec(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(Num(x));
  return a;
}
std::vector<double> VecOf(const json& a) {
  std::vector<double> v;
  for (const json& x : a) v.push_back(Get(x));
  return v;
}

}  // namespace

std::string RecordToJson(const DesignRecord& r) {
  json j;
  j["seq"] = r.seq;
  j["x"] = Vec(r.x);
  j["ok"] = r.ok;
  j["reason"] = r.reason;
  j["margin"] = Num(r.statics.self_locking_margin_rel);
  json tasks = json::array();
  for (const TaskOutcome& t : r.tasks) {
    json o;
    o["ok"] = t.ok;
    o["reason"] = t.reason;
    o["calibration"] = Vec(t.calibration);
    o["objective"] = Num(t.calibration_objective);
    o["violation"] = Num(t.calibration_violation);
    o["evaluations"] = t.inner_evaluations;
    o["shift_time_s"] = Num(t.shift_time_s);
    o["energy_J"] = Num(t.electrical_energy_J);
    o["peak_A"] = Num(t.peak_current_A);
    o["limit_A"] = Num(t.current_limit_A);
    o["hold"] = Num(t.hold_violation);
    o["case_times"] = Vec(t.case_shift_time_s);
    tasks.push_back(o);
  }
  j["tasks"] = tasks;
  // %.17g round trip: nlohmann writes doubles with enough digits to read back exactly.
  return j.dump();
}

DesignRecord RecordFromJson(const std::string& text) {
  const json j = json::parse(text);
  DesignRecord r;
  r.seq = j.at("seq").get<std::size_t>();
  r.x = VecOf(j.at("x"));
  r.ok = j.at("ok").get<bool>();
  r.reason = j.at("reason").get<std::string>();
  r.statics.self_locking_margin_rel = Get(j.at("margin"));
  for (const json& o : j.at("tasks")) {
    TaskOutcome t;
    t.ok = o.at("ok").get<bool>();
    t.reason = o.at("reason").get<std::string>();
    t.calibration = VecOf(o.at("calibration"));
    t.calibration_objective = Get(o.at("objective"));
    t.calibration_violation = Get(o.at("violation"));
    t.inner_evaluations = o.at("evaluations").get<std::size_t>();
    t.shift_time_s = Get(o.at("shift_time_s"));
    t.electrical_energy_J = Get(o.at("energy_J"));
    t.peak_current_A = Get(o.at("peak_A"));
    t.current_limit_A = Get(o.at("limit_A"));
    t.hold_violation = Get(o.at("hold"));
    t.case_shift_time_s = VecOf(o.at("case_times"));
    r.tasks.push_back(t);
  }
  return r;
}

DesignStore::DesignStore(const std::string& path, const std::string& problem_hash, bool restart)
    : store_(path, "design store", {"designs"}) {
  store_.Exec("CREATE TABLE IF NOT EXISTS designs(key TEXT PRIMARY KEY, seq INTEGER, record TEXT, "
              "evaluations INTEGER)");
  const std::string stored = store_.Meta("problem_hash");
  if (!stored.empty() && stored != problem_hash) {
    if (!restart)
      throw InputError(path + ": holds the designs of a different problem (hash " + stored +
                       ", this problem " + problem_hash +
                       "); use --restart to discard them, or another --out");
    store_.Exec("DELETE FROM designs");
  }
  store_.SetMeta("problem_hash", problem_hash);
}

// One row, one statement: SQLite commits it on its own, so a design is stored whole or not.
void DesignStore::Put(const std::string& key, const DesignRecord& r) {
  store_
      .Prepare("INSERT INTO designs(key, seq, record, evaluations) VALUES(?, ?, ?, 1) "
               "ON CONFLICT(key) DO UPDATE SET record=excluded.record, "
               "evaluations=evaluations+1")
      .BindText(1, key)
      .BindInt(2, static_cast<long long>(r.seq))
      .BindText(3, RecordToJson(r))
      .Run();
}

std::vector<std::pair<std::string, DesignRecord>> DesignStore::All() const {
  std::vector<std::pair<std::string, DesignRecord>> out;
  SqliteStatement st = store_.Prepare("SELECT key, record FROM designs ORDER BY seq");
  while (st.Step()) out.emplace_back(st.Text(0), RecordFromJson(st.Text(1)));
  return out;
}

long DesignStore::TotalWrites() const {
  SqliteStatement st = store_.Prepare("SELECT COALESCE(SUM(evaluations), 0) FROM designs");
  return st.Step() ? static_cast<long>(st.Int(0)) : 0;
}

}  // namespace wedgeshift
