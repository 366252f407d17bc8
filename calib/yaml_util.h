#pragma once
// Small strict-YAML helpers for the calib files (fit problems, mappings, synth-log specs):
// every error is one line "<file>: <key>: <what is wrong>; <what is allowed>".
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace wedgeshift {

// Parses the file; InputError when it cannot be opened or is not YAML (with its line).
YAML::Node LoadYamlDoc(const std::string& path);
// Rejects keys of map `n` not in `allowed` (did you mean ..., allowed keys).
void CheckKeys(const YAML::Node& n, const std::string& where,
               const std::vector<std::string>& allowed);
// n[key] as a finite number in [lo, hi]; InputError when missing, not a number or out of range.
double ReadNumber(const YAML::Node& n, const std::string& key, const std::string& where,
                  double lo, double hi);
double ReadNumberOr(const YAML::Node& n, const std::string& key, const std::string& where,
                    double lo, double hi, double fallback);
int ReadIntOr(const YAML::Node& n, const std::string& key, const std::string& where, int lo,
              int hi, int fallback);
bool ReadFlagOr(const YAML::Node& n, const std::string& key, const std::string& where,
                bool fallback);
// n[key] as text; InputError when missing or not a scalar.
std::string ReadText(const YAML::Node& n, const std::string& key, const std::string& where);
std::string ReadTextOr(const YAML::Node& n, const std::string& key, const std::string& where,
                       const std::string& fallback);
// "<where>.<key>" for a root "<file>" gives "<file>: <key>".
std::string KeyWhere(const std::string& where, const std::string& key);
// A file name an output may take inside the output folder: one plain name (no folder part, not
// absolute, not "." or "..", no NUL); InputError "<where>: '<name>' ..." otherwise, so a
// spec can never make a command write outside its --out (issue 21 §2).
void CheckPlainFileName(const std::string& name, const std::string& where);
// `name` relative to the directory of `file` (absolute names unchanged).
std::string RelativeTo(const std::string& file, const std::string& name);

}  // namespace wedgeshift
