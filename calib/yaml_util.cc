#include "calib/yaml_util.h"

#include <cmath>
#include <filesystem>

#include "io/input_file.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

std::string KeyWhere(const std::string& where, const std::string& key) {
  return FieldWhere(where, key);
}

YAML::Node LoadYamlDoc(const std::string& path) {
  const std::string text = ReadInputFile(path, "a YAML file");
  if (text.find('\0') != std::string::npos)
    throw InputError(path + ": not a text file (it holds a NUL byte); expected YAML text");
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": line " + std::to_string(e.mark.line + 1) + ": not valid YAML (" +
                     e.msg + ")");
  }
}

void CheckKeys(const YAML::Node& n, const std::string& where,
               const std::vector<std::string>& allowed) {
  for (const auto& kv : n) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || a == k;
    if (!ok)
      throw InputError(KeyWhere(where, k) + ": unknown key" + DidYouMean(k, allowed) +
                       "; allowed keys: " + JoinList(allowed));
  }
}

double ReadNumber(const YAML::Node& n, const std::string& key, const std::string& where,
                  double lo, double hi) {
  const std::string w = KeyWhere(where, key);
  const YAML::Node v = n[key];
  if (!v) throw InputError(w + ": missing; expected a number in " + RangeText(lo, hi, UnitOfKey(key)));
  double x = 0.0;
  bool ok = v.IsScalar() && v.Tag() != "!";  // a quoted scalar is text
  if (ok) {
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok || !std::isfinite(x))
    throw InputError(w + ": expected a number in " + RangeText(lo, hi, UnitOfKey(key)));
  if (x < lo || x > hi)
    throw InputError(w + ": " + FormatNumber(x) + " is out of range " +
                     RangeText(lo, hi, UnitOfKey(key)));
  return x;
}

double ReadNumberOr(const YAML::Node& n, const std::string& key, const std::string& where,
                    double lo, double hi, double fallback) {
  return n[key] ? ReadNumber(n, key, where, lo, hi) : fallback;
}

int ReadIntOr(const YAML::Node& n, const std::string& key, const std::string& where, int lo,
              int hi, int fallback) {
  if (!n[key]) return fallback;
  const double x = ReadNumber(n, key, where, lo, hi);
  if (x != std::floor(x)) throw InputError(KeyWhere(where, key) + ": expected a whole number");
  return int(x);
}

bool ReadFlagOr(const YAML::Node& n, const std::string& key, const std::string& where,
                bool fallback) {
  if (!n[key]) return fallback;
  try {
    return n[key].as<bool>();
  } catch (const YAML::Exception&) {
    throw InputError(KeyWhere(where, key) + ": expected true or false");
  }
}

std::string ReadText(const YAML::Node& n, const std::string& key, const std::string& where) {
  const YAML::Node v = n[key];
  if (!v || !v.IsScalar() || v.Scalar().empty())
    throw InputError(KeyWhere(where, key) + ": " + (v ? "expected text" : "missing"));
  return v.Scalar();
}

std::string ReadTextOr(const YAML::Node& n, const std::string& key, const std::string& where,
                       const std::string& fallback) {
  return n[key] ? ReadText(n, key, where) : fallback;
}

std::string RelativeTo(const std::string& file, const std::string& name) {
  const std::filesystem::path p(name);
  if (p.is_absolute()) return name;
  return (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
}

}  // namespace wedgeshift

namespace wedgeshift {

void CheckPlainFileName(const std::string& name, const std::string& where) {
  const bool bad = name.empty() || name == "." || name == ".." ||
                   name.find_first_of("/\\") != std::string::npos ||
                   name.find('\0') != std::string::npos;
  if (bad)
    throw InputError(where + ": '" + name + "' is not a plain file name; outputs are written " +
                     "inside --out, so give a name without '/', '\\', '..' or an absolute path");
}

}  // namespace wedgeshift
