#include "io/yaml_archive.h"

#include <iostream>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <yaml-cpp/depthguard.h>

#include "io/csv.h"
#include "io/input_file.h"

namespace wedgeshift {
namespace yaml_internal {

namespace {

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// A plain (unquoted) scalar that reads as a number. A quoted "5" is text: the file said so.
bool AsNumber(const YAML::Node& n, double* v) {
  if (!n.IsScalar() || n.Tag() == "!") return false;
  try {
    *v = n.as<double>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

bool AsInt(const YAML::Node& n, int* v) {
  if (!n.IsScalar() || n.Tag() == "!") return false;
  try {
    *v = n.as<int>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

bool AsBool(const YAML::Node& n, bool* v) {
  if (!n.IsScalar() || n.Tag() == "!") return false;
  try {
    *v = n.as<bool>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

std::string KindOf(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "an empty value";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  double v;
  if (AsNumber(n, &v)) return "the number " + n.Scalar();
  return "the text '" + n.Scalar() + "'";
}

// Reads a number and checks it against [min, max] (key units).
double ReadNumber(const Source& s, double min, double max, const std::string& unit,
                  const std::string& expected, const char* doc) {
  double v = 0.0;
  if (!AsNumber(s.node, &v)) {
    // A plain number too large for a double (1e400) is a number out of range, not text.
    if (s.node.IsScalar() && s.node.Tag() != "!") {
      const std::string& t = s.node.Scalar();
      char* end = nullptr;
      errno = 0;
      (void)std::strtod(t.c_str(), &end);
      if (!t.empty() && end == t.c_str() + t.size() && errno == ERANGE)
        throw InputError(Loc(s) + ": " + t + " is out of range " + RangeText(min, max, unit) +
                         DocText(doc));
    }
    ThrowType(s, expected, doc);
  }
  if (!(v >= min && v <= max))
    throw InputError(Loc(s) + ": " + FormatNumber(v) + " is out of range " +
                     RangeText(min, max, unit) + DocText(doc));
  return v;
}

std::string ReadText(const Source& s, const std::string& expected, const char* doc) {
  if (!s.node.IsScalar()) ThrowType(s, expected, doc);
  return s.node.Scalar();
}

// A sequence of numbers in [min, max], each error naming its element.
std::vector<double> ReadNumbers(const Source& s, double min, double max,
                                const std::string& unit, const std::string& expected,
                                const char* doc) {
  if (!s.node.IsSequence()) ThrowType(s, expected, doc);
  std::vector<double> out;
  out.reserve(s.node.size());
  for (std::size_t i = 0; i < s.node.size(); ++i) {
    Source e{s.node[i], s.file, s.dir, IndexKey(s.path, i)};
    out.push_back(ReadNumber(e, min, max, unit, "a number in " + RangeText(min, max, unit), doc));
  }
  return out;
}

// Time stamps of a profile: seconds, strictly increasing.
void CheckIncreasing(const Source& s, const std::vector<double>& t) {
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw InputError(Loc(s) + "[" + std::to_string(i) + "]: " + FormatNumber(t[i]) +
                       (t[i] == t[i - 1] ? " repeats " : " goes back from ") +
                       FormatNumber(t[i - 1]) + "; time must be strictly increasing");
}

Profile ReadProfile(const Source& s, const ProfileField& f) {
  const std::string unit = UnitOfKey(f.value_key);
  const std::string range = RangeText(f.min, f.max, unit);
  const std::string vk = f.value_key;
  const std::string expected = "a number in " + range + " (constant), {time_s: [...], " + vk +
                               ": [...]} or {csv: <file.csv>, time_column: time_s, "
                               "value_column: " + vk + "}";
  double constant = 0.0;
  if (AsNumber(s.node, &constant)) {
    return Profile::Constant(ReadNumber(s, f.min, f.max, unit, expected, f.doc) * f.to_si);
  }
  if (!s.node.IsMap()) ThrowType(s, expected, f.doc);

  const bool from_csv = s.node["csv"].IsDefined();
  const std::vector<std::string> allowed =
      from_csv ? std::vector<std::string>{"csv", "time_column", "value_column"}
               : std::vector<std::string>{"time_s", vk};
  for (auto it = s.node.begin(); it != s.node.end(); ++it) {
    const std::string k = it->first.IsScalar() ? it->first.Scalar() : "?";
    if (!Contains(allowed, k))
      throw InputError(Loc(s) + "." + k + ": unknown key" + DidYouMean(k, allowed) +
                       "; allowed keys: time_s, " + vk +
                       " (inline) or csv, time_column, value_column (from a CSV file)");
  }
  const auto child = [&s](const std::string& k) {
    return Source{s.node[k], s.file, s.dir, s.path + "." + k};
  };

  Profile p;
  if (!from_csv) {
    for (const std::string& k : allowed)
      if (!s.node[k].IsDefined())
        throw InputError(Loc(s) + "." + k + ": missing required key; a profile map needs " +
                         "time_s and " + vk + " lists of equal length" + DocText(f.doc));
    const Source ts = child("time_s"), vs = child(vk);
    p.time = ReadNumbers(ts, -kProfileTimeMax, kProfileTimeMax, "s", "a list of times in s",
                         f.doc);
    std::vector<double> v = ReadNumbers(vs, f.min, f.max, unit, "a list of numbers in " + range,
                                        f.doc);
    if (p.time.empty())
      throw InputError(Loc(ts) + ": empty list; a profile needs at least one point");
    if (v.size() != p.time.size())
      throw InputError(Loc(s) + ": time_s has " + std::to_string(p.time.size()) +
                       " values and " + vk + " has " + std::to_string(v.size()) +
                       "; they must have equal length");
    CheckIncreasing(ts, p.time);
    for (double& x : v) x *= f.to_si;
    p.value = std::move(v);
    return p;
  }

  const std::string csv_name = ReadText(child("csv"), "the name of a CSV file", f.doc);
  std::string time_col = "time_s", value_col = vk;
  if (s.node["time_column"].IsDefined())
    time_col = ReadText(child("time_column"), "a column name", f.doc);
  if (s.node["value_column"].IsDefined())
    value_col = ReadText(child("value_column"), "a column name", f.doc);
  const std::string csv_path = ResolveRelative(s.dir, csv_name);
  // InputFileProblem uses stat(): a name the OS refuses (too long, bad bytes) is an error
  // about that name, where std::filesystem's throwing queries would escape as filesystem_error.
  const std::string why = InputFileProblem(csv_path, "a CSV file", kMaxLogFileBytes);
  if (!why.empty())
    throw InputError(Loc(child("csv")) + ": cannot open CSV file '" + csv_path + "' (" + why +
                     "; relative to " + (s.dir.empty() ? std::string("the working directory")
                                                        : s.dir) + ")");
  const CsvTable table = ReadCsv(csv_path);
  const std::size_t tj = table.ColumnIndex(time_col), vj = table.ColumnIndex(value_col);
  if (table.rows.empty())
    throw InputError(table.file + ": no data rows; profile " + Loc(s) + " needs at least one");
  table.CheckStrictlyIncreasing(time_col);
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const double tv = table.rows[i][tj];
    if (!(std::abs(tv) <= kProfileTimeMax))
      throw InputError(table.file + ": line " + std::to_string(table.lines[i]) + ": " +
                       time_col + ": " + FormatNumber(tv) + " is out of range " +
                       RangeText(-kProfileTimeMax, kProfileTimeMax, "s") + " (profile " +
                       Loc(s) + ")");
    const double v = table.rows[i][vj];
    if (!(v >= f.min && v <= f.max))
      throw InputError(table.file + ": line " + std::to_string(table.lines[i]) + ": " +
                       value_col + ": " + FormatNumber(v) + " is out of range " + range +
                       DocText(f.doc));
    p.time.push_back(table.rows[i][tj]);
    p.value.push_back(v * f.to_si);
  }
  return p;
}

// Plain scalars that YAML would not read back as the same text.
bool PlainSafe(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '/' ||
          c == '-' || c == '+'))
      return false;
  if (s[0] == '-' || s[0] == '.') return std::isdigit(static_cast<unsigned char>(s.back())) != 0;
  std::string lower = s;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  static const char* const kSpecial[] = {"true", "false", "yes", "no", "on", "off",
                                         "y",    "n",     "null", "~"};
  for (const char* w : kSpecial)
    if (lower == w) return false;
  return true;
}

void EmitText(YAML::Emitter* e, const std::string& s) {
  if (PlainSafe(s))
    *e << s;
  else
    *e << YAML::DoubleQuoted << s;
}

std::string YamlNumber(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return FormatNumber(v);  // shortest text that reads back exactly (≤ %.17g)
}

void EmitNumbers(YAML::Emitter* e, const std::vector<double>& v, double to_si) {
  *e << YAML::Flow << YAML::BeginSeq;
  for (double x : v) *e << YamlNumber(ToKeyUnits(x, to_si));
  *e << YAML::EndSeq;
}

}  // namespace

// ---- helpers --------------------------------------------------------------------------------

std::string Loc(const Source& s) { return s.path.empty() ? s.file : s.file + ": " + s.path; }

std::string DocText(const char* doc) {
  return (doc != nullptr && *doc != '\0') ? " (" + std::string(doc) + ")" : std::string();
}

std::string DirOf(const std::string& file) {
  return std::filesystem::path(file).parent_path().string();
}

std::string ResolveRelative(const std::string& dir, const std::string& name) {
  const std::filesystem::path p(name);
  if (p.is_absolute() || dir.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(dir) / p).lexically_normal().string();
}

std::string ParseErrorText(const YAML::ParserException& e) {
  const std::string where = "line " + std::to_string(e.mark.line + 1) + ", column " +
                            std::to_string(e.mark.column + 1);
  if (const auto* deep = dynamic_cast<const YAML::DeepRecursion*>(&e))
    return where + ": invalid YAML: nested more than " + std::to_string(deep->depth() - 1) +
           " levels deep (the YAML parser's limit); a config needs only a few levels of maps "
           "and lists";
  return where + ": invalid YAML: " + e.msg;
}

YAML::Node LoadDocument(const std::string& path, const std::string& context,
                        const std::string& hint) {
  // Read the text first: a stream that fails inside yaml-cpp (a directory reads as EISDIR)
  // escapes as std::ios_base::failure, without the file name, and leaks the parser.
  const auto fail = [&](const std::string& why) -> InputError {
    if (context.empty()) return InputError(path + ": cannot open YAML file (" + why + ")" + hint);
    return InputError(context + ": cannot open component file '" + path + "' (" + why + ")" +
                      hint);
  };
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {  // a folder, FIFO, device or huge file: say so
    const std::string why = InputFileProblem(path, "a YAML file", kMaxConfigFileBytes);
    if (!why.empty()) throw fail(why);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fail(std::strerror(errno));
  std::string text;
  {
    std::ostringstream buf;
    buf << in.rdbuf();
    if (in.bad()) throw fail(std::string("read error: ") + std::strerror(errno));
    text = buf.str();
  }
  if (text.find('\0') != std::string::npos)
    throw InputError(path + ": not a text file (it holds a NUL byte); expected YAML text");
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(path + ": " + ParseErrorText(e));
  }
  // yaml-cpp's Load() would silently drop everything after a '---'.
  if (docs.size() > 1)
    throw InputError(path + ": holds " + std::to_string(docs.size()) +
                     " YAML documents (separated by '---'); a config file holds one");
  return docs.empty() ? YAML::Node() : docs[0];
}

Source OpenComponent(LoadSession* session, const Source& ref, const std::string& expected,
                     const std::string& full) {
  if (ref.node.Tag() != "!" && !ref.node.IsNull()) {
    double v;
    if (AsNumber(ref.node, &v)) ThrowType(ref, expected, "");
  }
  const std::string shown = ResolveRelative(ref.dir, ref.node.Scalar());
  const std::string key = ResolveRelative("", std::filesystem::absolute(shown).string());
  if (Contains(session->open_files, key))
    throw InputError(Loc(ref) + ": component file '" + shown +
                     "' includes itself (directly or through other files)");
  const std::string base = ref.dir.empty() ? std::string("the working directory") : ref.dir;
  YAML::Node node = LoadDocument(shown, Loc(ref), "; a file name is relative to " + base);
  session->open_files.push_back(key);
  // One file may serve several keys (both actuators): name the key too.
  return Source{node, full.empty() ? shown : shown + " (for " + full + ")", DirOf(shown), ""};
}

void ThrowType(const Source& s, const std::string& expected, const char* doc) {
  throw InputError(Loc(s) + ": expected " + expected + ", got " + KindOf(s.node) +
                   DocText(doc));
}

bool IsOverrideFile(const std::string& file) {
  return file == "--set" ||
         (file.size() > 5 && file.compare(file.size() - 5, 5, ": set") == 0);
}

std::string OverrideText(const PendingOverride& o) {
  if (o.origin.empty()) return "--set " + o.path + "=" + o.value;
  const std::string derived = o.origin.substr(0, o.origin.rfind(": set"));
  return "set: entry " + o.path + ": " + o.value + " of " + derived;
}

std::string OverrideFile(const PendingOverride& o) {
  return o.origin.empty() ? std::string("--set") : o.origin;
}

bool HasNameField(const std::vector<std::string>& text_keys) {
  return Contains(text_keys, "name");
}

// ---- LoadSession ----------------------------------------------------------------------------

LoadSession::LoadSession(const Overrides& o) {
  for (const Override& item : o.items) {
    PendingOverride p;
    try {
      p.segs = SplitParameterPath(item.path);
    } catch (const InputError& e) {
      throw InputError(OverrideFile(p) + ": " + e.what());
    }
    p.path = item.path;
    p.value = item.value;
    p.origin = item.origin;
    p.dir = item.dir;
    overrides.push_back(std::move(p));
  }
  open_files.reserve(8);
}

void LoadSession::CheckAllUsed(const std::string& file) const {
  for (const PendingOverride& o : overrides) {
    if (o.used) continue;
    std::string msg = o.origin.empty() ? file + ": unknown key in --set: '" + o.path + "'"
                                       : o.origin + ": unknown key '" + o.path + "'";
    const std::string hint = DidYouMean(o.path, known_paths);
    if (!hint.empty()) {
      msg += hint;
    } else {
      std::vector<std::string> tops;
      for (const std::string& k : known_paths) {
        const std::string top = k.substr(0, k.find_first_of(".["));
        if (!Contains(tops, top)) tops.push_back(top);
      }
      msg += "; top-level keys: " + JoinList(tops);
    }
    throw InputError(msg);
  }
}

std::string LoadSession::NoteSince(std::size_t first) const {
  if (first >= applied.size()) return "";
  std::string list;
  for (std::size_t i = first; i < applied.size(); ++i)
    list += (list.empty() ? "" : ", ") + OverrideText(*applied[i]);
  return std::string(applied.size() - first == 1 ? " (value from " : " (values from ") + list +
         ")";
}

// ---- YamlReader -----------------------------------------------------------------------------

Source YamlReader::OverrideSource(const PendingOverride& o, const std::string& full) const {
  YAML::Node node;
  try {
    node = YAML::Load(o.value);
  } catch (const YAML::ParserException& e) {
    throw InputError(OverrideFile(o) + ": " + full + ": cannot read '" + o.value +
                     "' as YAML: " + ParseErrorText(e));
  }
  return Source{node, OverrideFile(o), o.dir, full};
}

bool YamlReader::Take(const char* key, bool required, const std::string& expected,
                      const char* doc, Source* out) {
  const std::string full = JoinKey(full_, key);
  session_->known_paths.push_back(full);
  if (!alias_.empty()) session_->known_paths.push_back(JoinKey(alias_, key));
  PendingOverride* exact = nullptr;
  for (const Match& m : matches_)
    if (m.pos + 1 == m.o->segs.size() && m.o->segs[m.pos] == key) {
      m.o->used = true;
      exact = m.o;  // the last one wins
    }
  if (exact != nullptr) {
    session_->Apply(exact);
    *out = OverrideSource(*exact, full);
    session_->Record(full, Loc(*out), true);
    return true;
  }
  const YAML::Node& map = src_.node;
  if (map.IsMap()) {
    const YAML::Node v = map[key];
    if (v.IsDefined()) {
      *out = Source{v, src_.file, src_.dir, JoinKey(src_.path, key)};
      session_->Record(full, Loc(*out), IsOverrideFile(src_.file));
      return true;
    }
  }
  if (required && !partial_) {
    // A section the new kind needs, missing because an override changed the kind: say so.
    std::string note;
    for (const PendingOverride* o : session_->applied)
      if (o->path == "kind") note = " (kind from " + OverrideText(*o) + ")";
    throw InputError(Loc(Source{YAML::Node(), src_.file, "", JoinKey(src_.path, key)}) +
                     ": missing required key; expected " + expected + DocText(doc) + note);
  }
  return false;
}

std::vector<Match> YamlReader::Deeper(const char* key) const {
  std::vector<Match> out;
  for (const Match& m : matches_)
    if (m.pos + 1 < m.o->segs.size() && m.o->segs[m.pos] == key) out.push_back({m.o, m.pos + 1});
  return out;
}

void YamlReader::CheckKeys(const std::vector<std::string>& allowed) const {
  const YAML::Node& n = src_.node;
  if (!n.IsDefined() || n.IsNull()) return;  // an empty document: only defaults
  if (!n.IsMap())
    throw InputError(Loc(src_) + ": expected a map of keys (" + JoinList(allowed) + "), got " +
                     KindOf(n));
  std::vector<std::string> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    if (!it->first.IsScalar())
      throw InputError(Loc(src_) + ": a key must be a word, got " + KindOf(it->first) +
                       "; allowed keys: " + JoinList(allowed));
    const std::string k = it->first.Scalar();
    const std::string where = Loc(Source{YAML::Node(), src_.file, "", JoinKey(src_.path, k)});
    if (Contains(seen, k)) throw InputError(where + ": duplicate key; each key may appear once");
    seen.push_back(k);
    if (allowed.empty())
      throw InputError(where + ": unknown key; " + Loc(src_) + " takes no keys");
    if (!Contains(allowed, k))
      throw InputError(where + ": unknown key" + DidYouMean(k, allowed) +
                       "; allowed keys: " + JoinList(allowed));
  }
}

std::string YamlReader::PeekName(const Source& s) {
  if (!s.node.IsMap()) return "";
  const YAML::Node n = s.node["name"];
  return n.IsDefined() && n.IsScalar() ? n.Scalar() : std::string();
}

std::vector<Match> YamlReader::ElementMatches(const std::vector<Match>& list_matches,
                                              std::size_t index, const std::string& name,
                                              PendingOverride** exact) const {
  std::vector<Match> out;
  for (const Match& m : list_matches) {
    const std::string& sel = m.o->segs[m.pos];
    std::size_t k = 0;
    const bool hit = ParseIndex(sel, &k) ? k == index : (!name.empty() && sel == name);
    if (!hit) continue;
    if (m.pos + 1 == m.o->segs.size()) {
      session_->Apply(m.o);
      *exact = m.o;
    } else {
      out.push_back({m.o, m.pos + 1});
    }
  }
  return out;
}

void YamlReader::Visit(const Quantity& f) {
  const std::string unit = UnitOfKey(f.key);
  const std::string expected = "a number in " + RangeText(f.min, f.max, unit);
  Source s;
  if (!Take(f.key, f.required, expected, f.doc, &s)) return;
  *f.value = ReadNumber(s, f.min, f.max, unit, expected, f.doc) * f.to_si;
}

void YamlReader::Visit(const Count& f) {
  const std::string range = RangeText(f.min, f.max, "");
  const std::string expected = "an integer in " + range;
  Source s;
  if (!Take(f.key, f.required, expected, f.doc, &s)) return;
  int v = 0;
  if (!AsInt(s.node, &v)) ThrowType(s, expected, f.doc);
  if (v < f.min || v > f.max)
    throw InputError(Loc(s) + ": " + std::to_string(v) + " is out of range " + range +
                     DocText(f.doc));
  *f.value = v;
}

void YamlReader::Visit(const Flag& f) {
  const std::string expected = "true or false";
  Source s;
  if (!Take(f.key, f.required, expected, f.doc, &s)) return;
  bool v = false;
  if (!AsBool(s.node, &v)) ThrowType(s, expected, f.doc);
  *f.value = v;
}

void YamlReader::Visit(const Text& f) {
  const std::string expected = "text";
  Source s;
  if (!Take(f.key, f.required, expected, f.doc, &s)) return;
  *f.value = ReadText(s, expected, f.doc);
}

void YamlReader::Visit(const Choice& f) {
  const std::string expected = "one of: " + JoinList(f.allowed);
  Source s;
  if (!Take(f.key, f.required, expected, f.doc, &s)) return;
  const std::string v = ReadText(s, expected, f.doc);
  if (!Contains(f.allowed, v))
    throw InputError(Loc(s) + ": '" + v + "' is not allowed" + DidYouMean(v, f.allowed) +
                     "; allowed: " + JoinList(f.allowed) + DocText(f.doc));
  *f.value = v;
}

void YamlReader::Visit(const Series& f) {
  const std::string unit = UnitOfKey(f.key);
  const std::string expected = "a list of at least " + std::to_string(f.min_size) +
                               " numbers in " + RangeText(f.min, f.max, unit);
  Source s;
  if (Take(f.key, f.required, expected, f.doc, &s)) {
    std::vector<double> v = ReadNumbers(s, f.min, f.max, unit, expected, f.doc);
    if (static_cast<int>(v.size()) < f.min_size)
      throw InputError(Loc(s) + ": has " + std::to_string(v.size()) + " values; expected " +
                       expected + DocText(f.doc));
    for (double& x : v) x *= f.to_si;
    *f.value = std::move(v);
  }
  // Element overrides: planetary.K[1]=2.1.
  for (const Match& m : matches_) {
    std::size_t i = 0;
    if (m.pos + 2 != m.o->segs.size() || m.o->segs[m.pos] != f.key ||
        !ParseIndex(m.o->segs[m.pos + 1], &i))
      continue;
    session_->Apply(m.o);
    const std::string full = IndexKey(JoinKey(full_, f.key), i);
    session_->Record(full, OverrideFile(*m.o) + ": " + full, true);
    if (i >= f.value->size())
      throw InputError(OverrideFile(*m.o) + ": " + full + ": index " + std::to_string(i) + " is out of range; " +
                       f.key + " has " + std::to_string(f.value->size()) + " values");
    const Source o = OverrideSource(*m.o, full);
    (*f.value)[i] = ReadNumber(o, f.min, f.max, unit, "a number in " +
                               RangeText(f.min, f.max, unit), f.doc) * f.to_si;
  }
}

void YamlReader::Visit(const Grid& f) {
  const std::string unit = UnitOfKey(f.key);
  const std::string expected =
      "a list of rows (lists) of numbers in " + RangeText(f.min, f.max, unit) +
      ", all rows of equal length";
  Source s;
  if (!Take(f.key, f.required, expected, f.doc, &s)) return;
  if (!s.node.IsSequence() || s.node.size() == 0) ThrowType(s, expected, f.doc);
  std::vector<std::vector<double>> grid;
  for (std::size_t r = 0; r < s.node.size(); ++r) {
    Source row{s.node[r], s.file, s.dir, IndexKey(s.path, r)};
    std::vector<double> v = ReadNumbers(row, f.min, f.max, unit, expected, f.doc);
    if (v.empty()) throw InputError(Loc(row) + ": empty row; expected " + expected);
    if (!grid.empty() && v.size() != grid[0].size())
      throw InputError(Loc(row) + ": has " + std::to_string(v.size()) + " values, row 0 has " +
                       std::to_string(grid[0].size()) + "; all rows must have equal length");
    for (double& x : v) x *= f.to_si;
    grid.push_back(std::move(v));
  }
  *f.value = std::move(grid);
}

void YamlReader::Visit(const TextList& f) {
  const std::string expected = "a list of words";
  Source s;
  if (!Take(f.key, f.required, expected, f.doc, &s)) return;
  if (!s.node.IsSequence()) ThrowType(s, expected, f.doc);
  std::vector<std::string> v;
  for (std::size_t i = 0; i < s.node.size(); ++i)
    v.push_back(ReadText(Source{s.node[i], s.file, s.dir, IndexKey(s.path, i)}, "a word",
                         f.doc));
  *f.value = std::move(v);
}

void YamlReader::Visit(const OverrideMap& f) {
  const std::string expected = "a map of dotted parameter keys to values";
  Source s;
  if (!Take(f.key, f.required, expected, f.doc, &s)) return;
  std::vector<std::string> v;
  if (s.node.IsSequence()) {
    // The older form of the optimiser's problem files: ["key=value", ...].
    for (std::size_t i = 0; i < s.node.size(); ++i)
      v.push_back(ReadText(Source{s.node[i], s.file, s.dir, IndexKey(s.path, i)},
                           "\"key=value\"", f.doc));
    std::cerr << "wedgeshift: note: " << Loc(s) << ": a list of \"key=value\" is deprecated; "
              << "write " << f.key << ": as a map {key: value}\n";
  } else if (s.node.IsMap()) {
    for (const auto& kv : s.node) {
      const std::string key = kv.first.as<std::string>();
      const Source vs{kv.second, s.file, s.dir, JoinKey(s.path, key)};
      if (kv.second.IsScalar()) {
        v.push_back(key + "=" + kv.second.Scalar());
      } else {
        YAML::Emitter e;  // a list or map value, as --set takes it: in flow form
        e << YAML::Flow << kv.second;
        v.push_back(key + "=" + e.c_str());
      }
    }
  } else {
    ThrowType(s, expected, f.doc);
  }
  *f.value = std::move(v);
}

void YamlReader::Visit(const Nested<NoKeys>& f) {
  // Scenario reads only the section of its kind: content in the other one, or an override
  // reaching into it, is an error that says so (not "unknown key" with no keys to offer).
  const std::string hint = std::string(": this section is read ") + f.doc +
                           "; remove it or change the scenario's kind";
  for (const Match& m : matches_)
    if (m.o->segs[m.pos] == f.key) {
      m.o->used = true;
      throw InputError(OverrideFile(*m.o) + ": " + m.o->path + hint);
    }
  if (!src_.node.IsMap()) return;
  const YAML::Node v = src_.node[f.key];
  if (!v.IsDefined() || v.IsNull()) return;
  std::string note;
  for (const PendingOverride* o : session_->applied)
    if (o->path == JoinKey(full_, "kind")) note = " (kind from " + OverrideText(*o) + ")";
  throw InputError(Loc(Source{v, src_.file, src_.dir, JoinKey(src_.path, f.key)}) + hint + note);
}

void YamlReader::Visit(const ProfileField& f) {
  Source s;
  if (!Take(f.key, f.required, "a profile (a number, {time_s: [...], " +
                                   std::string(f.value_key) + ": [...]} or {csv: <file>})",
            f.doc, &s)) {
    // No value here: knot overrides (below) still apply to the struct's default profile.
  } else {
    *f.value = ReadProfile(s, f);
  }
  // Knot overrides (issue 6): oncoming_force.F_n_N[1]=900, oncoming_force.time_s[1]=0.05;
  // the result is checked like a profile in the file (range, finite, increasing time).
  const std::string unit = UnitOfKey(f.value_key);
  for (const Match& m : matches_) {
    std::size_t i = 0;
    if (m.pos + 3 != m.o->segs.size() || m.o->segs[m.pos] != f.key) continue;
    const std::string& which = m.o->segs[m.pos + 1];
    if ((which != "time_s" && which != f.value_key) || !ParseIndex(m.o->segs[m.pos + 2], &i))
      continue;
    m.o->used = true;
    const std::string full = IndexKey(JoinKey(JoinKey(full_, f.key), which), i);
    Profile& p = *f.value;
    if (i >= p.time.size())
      throw InputError("--set: " + full + ": index " + std::to_string(i) + " is out of range; " +
                       f.key + " has " + std::to_string(p.time.size()) + " knots");
    const Source o = OverrideSource(*m.o, full);
    if (which == "time_s") {
      p.time[i] = ReadNumber(o, -1e4, 1e4, "s", "a time in " + RangeText(-1e4, 1e4, "s"), f.doc);
      CheckIncreasing(Source{YAML::Node(), "--set", "", JoinKey(JoinKey(full_, f.key), "time_s")},
                      p.time);
    } else {
      p.value[i] = ReadNumber(o, f.min, f.max, unit, "a number in " +
                              RangeText(f.min, f.max, unit), f.doc) * f.to_si;
    }
  }
}

// ---- YamlWriter -----------------------------------------------------------------------------

void YamlWriter::Visit(const Quantity& f) {
  *e_ << YAML::Key << f.key << YAML::Value << YamlNumber(ToKeyUnits(*f.value, f.to_si));
}

void YamlWriter::Visit(const Count& f) { *e_ << YAML::Key << f.key << YAML::Value << *f.value; }

void YamlWriter::Visit(const Flag& f) {
  *e_ << YAML::Key << f.key << YAML::Value << (*f.value ? "true" : "false");
}

void YamlWriter::Visit(const Text& f) {
  *e_ << YAML::Key << f.key << YAML::Value;
  EmitText(e_, *f.value);
}

void YamlWriter::Visit(const Choice& f) {
  *e_ << YAML::Key << f.key << YAML::Value;
  EmitText(e_, *f.value);
}

void YamlWriter::Visit(const Series& f) {
  *e_ << YAML::Key << f.key << YAML::Value;
  EmitNumbers(e_, *f.value, f.to_si);
}

void YamlWriter::Visit(const Grid& f) {
  *e_ << YAML::Key << f.key << YAML::Value << YAML::BeginSeq;
  for (const auto& row : *f.value) EmitNumbers(e_, row, f.to_si);
  *e_ << YAML::EndSeq;
}

void YamlWriter::Visit(const TextList& f) {
  *e_ << YAML::Key << f.key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& s : *f.value) EmitText(e_, s);
  *e_ << YAML::EndSeq;
}

void YamlWriter::Visit(const OverrideMap& f) {
  *e_ << YAML::Key << f.key << YAML::Value << YAML::BeginMap;
  for (const std::string& kv : *f.value) {
    const std::size_t eq = kv.find('=');
    *e_ << YAML::Key << kv.substr(0, eq) << YAML::Value;
    EmitText(e_, eq == std::string::npos ? std::string() : kv.substr(eq + 1));
  }
  *e_ << YAML::EndMap;
}

void YamlWriter::Visit(const ProfileField& f) {
  *e_ << YAML::Key << f.key << YAML::Value;
  const Profile& p = *f.value;
  if (p.time.size() == 1 && p.time[0] == 0.0 && p.value.size() == 1) {
    *e_ << YamlNumber(ToKeyUnits(p.value[0], f.to_si));  // a constant
    return;
  }
  *e_ << YAML::BeginMap << YAML::Key << "time_s" << YAML::Value;
  EmitNumbers(e_, p.time, 1.0);
  *e_ << YAML::Key << f.value_key << YAML::Value;
  EmitNumbers(e_, p.value, f.to_si);
  *e_ << YAML::EndMap;
}

}  // namespace yaml_internal

// ---- LoadProvenance -------------------------------------------------------------------------

namespace {

std::vector<std::string> SplitOrEmpty(const std::string& path) {
  try {
    return SplitParameterPath(path);
  } catch (const InputError&) {
    return {};
  }
}

}  // namespace

std::string LoadProvenance::Locate(const std::string& message) const {
  const Entry* best = nullptr;
  for (const Entry& e : entries) {
    if (e.full.empty() || message.compare(0, e.full.size(), e.full) != 0) continue;
    if (message.size() > e.full.size()) {
      const char c = message[e.full.size()];
      if (c != ':' && c != '.' && c != '[' && c != ' ') continue;
    }
    if (best == nullptr || e.full.size() >= best->full.size()) best = &e;
  }
  if (best == nullptr) return root_file + ": " + message;
  const std::string rest = message.substr(best->full.size());
  std::string out;
  if (!rest.empty() && (rest[0] == '.' || rest[0] == '[')) {
    out = best->loc.find(": ") != std::string::npos
              ? best->loc + rest
              : best->loc + ": " + (rest[0] == '.' ? rest.substr(1) : rest);
  } else {
    out = best->loc + rest;
  }
  if (best->from_override || applied.empty()) return out;
  // The overrides that changed the part of the config the message blames: below the parent of
  // the blamed key (for a list element, below the list's owner: the other elements count).
  const std::size_t key_end = message.find_first_of(": ", best->full.size());
  std::vector<std::string> scope = SplitOrEmpty(message.substr(0, key_end));
  if (!scope.empty()) scope.pop_back();
  std::size_t index = 0;
  while (!scope.empty() && ParseIndex(scope.back(), &index)) scope.pop_back();
  std::string list;
  std::size_t count = 0;
  for (const Applied& a : applied) {
    const std::vector<std::string> segs = SplitOrEmpty(a.path);
    if (segs.size() < scope.size() || !std::equal(scope.begin(), scope.end(), segs.begin()))
      continue;
    list += (list.empty() ? "" : ", ") + a.text;
    ++count;
  }
  if (count == 0) return out;
  return out + (count == 1 ? " (value from " : " (values from ") + list + ")";
}

}  // namespace wedgeshift
