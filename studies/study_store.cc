#include "studies/study_store.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {
namespace {

std::string Ident(const std::string& name) {
  std::string q = "\"";
  for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::vector<std::string> JsonList(const std::string& text) {
  if (text.empty()) return {};
  return nlohmann::json::parse(text).get<std::vector<std::string>>();
}

}  // namespace

struct StudyStore::Cache {
  std::vector<std::string> inputs, outputs;
};

std::string HashText(const std::string& text) { return Fnv1aHex(text); }

namespace {
// The store's folder is created with it (a study's --out need not exist yet).
const std::string& WithParentFolder(const std::string& path) {
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  return path;
}
}  // namespace

StudyStore::StudyStore(const std::string& path)
    : store_(WithParentFolder(path), "results store", {"results"}), cache_(new Cache) {
  cache_->inputs = JsonList(Meta("inputs"));
  cache_->outputs = JsonList(Meta("outputs"));
}

StudyStore::~StudyStore() = default;

bool StudyStore::initialised() const { return !Meta("study_hash").empty(); }

std::string StudyStore::Meta(const std::string& key) const { return store_.Meta(key); }

void StudyStore::Initialise(const std::string& hash, const std::string& study_file,
                            const std::string& text, const std::vector<std::string>& inputs,
                            const std::vector<std::string>& outputs, long points) {
  SqliteTransaction tx(store_);
  Exec("DROP TABLE IF EXISTS results");
  std::string sql =
      "CREATE TABLE results(point INTEGER PRIMARY KEY, status TEXT NOT NULL, reason TEXT, "
      "wall_time_s REAL, rank INTEGER, evaluations INTEGER NOT NULL DEFAULT 1";
  for (const std::string& c : inputs) sql += ", " + Ident(c) + " REAL";
  for (const std::string& c : outputs) sql += ", " + Ident(c) + " REAL";
  Exec(sql + ")");
  Exec("DELETE FROM meta");
  auto put = [&](const std::string& k, const std::string& v) { store_.SetMeta(k, v); };
  put("study_file", study_file);
  put("study_text", text);
  put("inputs", nlohmann::json(inputs).dump());
  put("outputs", nlohmann::json(outputs).dump());
  put("points", std::to_string(points));
  put("evaluations_stored", "0");
  put("study_hash", hash);  // last: a store without it is not initialised
  tx.Commit();
  cache_->inputs = inputs;
  cache_->outputs = outputs;
}

std::vector<long> StudyStore::DonePoints() const {
  std::vector<long> out;
  // A store not initialised yet (a run killed between creating the file and Initialise, which
  // is one transaction) has no results table and holds no point.
  if (!initialised()) return out;
  SqliteStatement st = store_.Prepare("SELECT point FROM results ORDER BY point");
  while (st.Step()) out.push_back(static_cast<long>(st.Int(0)));
  return out;
}

// All rows and the evaluations counter in one transaction: a run killed at any moment stores
// each point whole or not at all.
void StudyStore::Write(const std::vector<EvalResult>& rows,
                       const std::vector<std::vector<double>>& inputs) {
  if (rows.empty()) return;
  const std::vector<std::string>& in = cache_->inputs;
  const std::vector<std::string>& out = cache_->outputs;
  std::string cols = "point, status, reason, wall_time_s, rank", marks = "?, ?, ?, ?, ?";
  for (const std::string& c : in) cols += ", " + Ident(c), marks += ", ?";
  for (const std::string& c : out) cols += ", " + Ident(c), marks += ", ?";
  const std::string sql = "INSERT INTO results(" + cols + ") VALUES(" + marks +
                          ") ON CONFLICT(point) DO UPDATE SET evaluations = evaluations + 1, "
                          "status = excluded.status, reason = excluded.reason, "
                          "wall_time_s = excluded.wall_time_s, rank = excluded.rank";
  SqliteTransaction tx(store_);
  SqliteStatement st = store_.Prepare(sql);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const EvalResult& e = rows[r];
    st.BindInt(1, e.point).BindText(2, StatusName(e.status));
    if (e.reason.empty()) st.BindNull(3);
    else st.BindText(3, e.reason);
    st.BindReal(4, e.wall_time_s).BindInt(5, e.rank);
    int i = 6;
    for (double v : inputs[r]) st.BindReal(i++, v);
    for (double v : e.outputs) st.BindReal(i++, v);
    st.Run();
    st.Reset();
  }
  Exec("UPDATE meta SET value = CAST(value AS INTEGER) + " + std::to_string(rows.size()) +
       " WHERE key = 'evaluations_stored'");
  tx.Commit();
}

std::vector<std::string> StudyStore::InputNames() const { return cache_->inputs; }
std::vector<std::string> StudyStore::OutputNames() const { return cache_->outputs; }

std::vector<StoredRow> StudyStore::ReadAll() const {
  std::vector<StoredRow> rows;
  const std::vector<std::string>& in = cache_->inputs;
  const std::vector<std::string>& out = cache_->outputs;
  std::string sql = "SELECT point, status, reason, wall_time_s, rank, evaluations";
  for (const std::string& c : in) sql += ", " + Ident(c);
  for (const std::string& c : out) sql += ", " + Ident(c);
  sql += " FROM results ORDER BY point";
  SqliteStatement st = store_.Prepare(sql);
  while (st.Step()) {
    StoredRow r;
    r.point = static_cast<long>(st.Int(0));
    r.status = st.Text(1);
    r.reason = st.Text(2);
    r.wall_time_s = st.IsNull(3) ? 0.0 : st.Real(3);
    r.rank = static_cast<int>(st.Int(4));
    r.evaluations = static_cast<int>(st.Int(5));
    int i = 6;
    for (std::size_t k = 0; k < in.size(); ++k) r.inputs.push_back(st.Real(i++));
    for (std::size_t k = 0; k < out.size(); ++k) r.outputs.push_back(st.Real(i++));
    rows.push_back(std::move(r));
  }
  return rows;
}

namespace {
std::string CsvNumber(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return FormatNumber(v);  // shortest text that reads back as exactly v
}
std::string CsvText(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}
}  // namespace

void ExportResultsCsv(const StudyStore& store, const std::string& csv_path) {
  const std::string tmp = csv_path + ".tmp";
  {
    std::ofstream o(tmp);
    if (!o) throw InputError(csv_path + ": cannot write");
    o << "point";
    for (const std::string& c : store.InputNames()) o << "," << CsvText(c);
    for (const std::string& c : store.OutputNames()) o << "," << CsvText(c);
    o << ",status,reason,wall_time_s,rank,evaluations\n";
    for (const StoredRow& r : store.ReadAll()) {
      o << r.point;
      for (double v : r.inputs) o << "," << CsvNumber(v);
      for (double v : r.outputs) o << "," << CsvNumber(v);
      o << "," << r.status << "," << CsvText(r.reason) << "," << CsvNumber(r.wall_time_s) << ","
        << r.rank << "," << r.evaluations << "\n";
    }
    if (!o) throw InputError(csv_path + ": error while writing");
  }
  std::filesystem::rename(tmp, csv_path);
}

}  // namespace wedgeshift
