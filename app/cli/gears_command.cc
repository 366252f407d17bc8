#include <iomanip>

#include <nlohmann/json.hpp>

#include "app/cli/commands.h"
#include "io/yaml_archive.h"
#include "core/powertrain/gearbox.h"

namespace wedgeshift {

int RunGears(const std::string& gearbox_file, bool json, std::ostream& out) {
  GearboxSpec spec;
  LoadYamlFile(gearbox_file, &spec);
  const std::vector<GearAnalysis> gears = AnalyzeAllGears(spec);
  if (json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (std::size_t g = 0; g < gears.size(); ++g) {
      const GearAnalysis& a = gears[g];
      nlohmann::ordered_json slips, torques;
      for (std::size_t k = 0; k < spec.clutches.size(); ++k)
        slips[spec.clutches[k].name] = a.slip_per_input_speed[k];
      for (std::size_t k = 0; k < spec.gears[g].locked.size(); ++k)
        torques[spec.gears[g].locked[k]] = a.locked_torque_per_input_torque[k];
      j.push_back({{"gear", a.gear},
                   {"ratio", a.ratio},
                   {"output_torque_per_input_torque", a.output_torque_per_input_torque},
                   {"slip_per_input_speed", slips},
                   {"locked_torque_per_input_torque", torques}});
    }
    out << j.dump(2) << "\n";
    return 0;
  }
  out << "gearbox " << gearbox_file << ": input " << spec.input << ", output " << spec.output
      << "\n\n";
  out << std::fixed << std::setprecision(3);
  out << "gear   ratio   slip / input speed:";
  for (const auto& c : spec.clutches) out << std::setw(8) << c.name;
  out << "   locked torque / input torque\n";
  for (std::size_t g = 0; g < gears.size(); ++g) {
    const GearAnalysis& a = gears[g];
    out << std::left << std::setw(5) << a.gear << std::right << std::setw(8) << a.ratio
        << std::setw(20) << "";
    for (double s : a.slip_per_input_speed) out << std::setw(8) << s;
    out << "   ";
    for (std::size_t k = 0; k < spec.gears[g].locked.size(); ++k)
      out << spec.gears[g].locked[k] << " " << a.locked_torque_per_input_torque[k] << "  ";
    out << "\n";
  }
  return 0;
}

}  // namespace wedgeshift
