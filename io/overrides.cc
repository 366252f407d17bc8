#include "io/overrides.h"

#include <cmath>
#include <cstdio>

#include "io/text.h"
#include "core/common/error.h"

namespace wedgeshift {

Override Overrides::ParseOne(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos)
    throw InputError("--set '" + assignment +
                     "': expected key=value, e.g. --set actuator.alpha_deg=9.5");
  Override o{TrimBlanks(assignment.substr(0, eq)), TrimBlanks(assignment.substr(eq + 1)), "", ""};
  if (o.path.empty())
    throw InputError("--set '" + assignment +
                     "': empty key before '='; expected key=value, e.g. actuator.alpha_deg=9.5");
  return o;
}

Overrides Overrides::Parse(const std::vector<std::string>& assignments) {
  Overrides o;
  for (const std::string& a : assignments) o.Add(a);
  return o;
}

void Overrides::Set(const std::string& path, const std::string& yaml_value) {
  if (path.empty()) throw InputError("override with an empty key path (value '" + yaml_value + "')");
  items.push_back(Override{path, yaml_value, "", ""});
}

void Overrides::Set(const std::string& path, double value) {
  if (std::isnan(value)) return Set(path, std::string(".nan"));
  if (std::isinf(value)) return Set(path, std::string(value > 0 ? ".inf" : "-.inf"));
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  Set(path, std::string(buf));
}

}  // namespace wedgeshift
