#include <cmath>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/cli/commands.h"
#include "io/yaml_archive.h"
#include "core/actuator/dual_wedge.h"
#include "core/actuator/wedge_statics.h"

namespace wedgeshift {
namespace {

nlohmann::ordered_json AtMu(const WedgeStaticsAtMu& s) {
  auto force = [](const StaticForce& f) {
    return nlohmann::ordered_json{{"s", f.s},
                                  {"F_n_per_A_N_per_A", f.per_amp_N_per_A},
                                  {"unbounded", f.unbounded}};
  };
  return {{"mu", s.mu},
          {"i_f_positive_slip", s.i_f_positive_slip},
          {"i_f_negative_slip", s.i_f_negative_slip},
          {"translational_self_locking", s.translational_self_locking},
          {"slope_A_slip_positive", force(s.slope_A_slip_positive)},
          {"slope_A_slip_negative", force(s.slope_A_slip_negative)},
          {"slope_B_slip_positive", force(s.slope_B_slip_positive)},
          {"slope_B_slip_negative", force(s.slope_B_slip_negative)},
          {"reinforced_N_per_A", s.reinforced_N_per_A},
          {"weakened_N_per_A", s.weakened_N_per_A},
          {"reinforced_at_I_max_N", s.reinforced_at_I_max_N},
          {"weakened_at_I_max_N", s.weakened_at_I_max_N},
          {"ratio_reinforced_to_weakened", s.ratio_reinforced_to_weakened},
          {"reinforced_unbounded", s.reinforced_unbounded}};
}

void PrintAtMu(const char* label, const WedgeStaticsAtMu& s, double I_max, std::ostream& out) {
  auto f = [](const StaticForce& x) {
    std::ostringstream o;
    if (x.unbounded) o << "unbounded (self-locking)";
    else o << std::fixed << std::setprecision(1) << x.per_amp_N_per_A << " N/A";
    return o.str();
  };
  out << label << " (mu = " << s.mu << ")\n"
      << "  eq 4  i_f (v > 0)                 " << s.i_f_positive_slip
      << (s.translational_self_locking ? "  (self-locking: tan α <= μ)" : "") << "\n"
      << "  eq 5  i_f (v < 0)                 " << s.i_f_negative_slip << "\n"
      << "  F_n per ampere   slope A, slip > 0: " << f(s.slope_A_slip_positive) << "\n"
      << "                   slope A, slip < 0: " << f(s.slope_A_slip_negative) << "\n"
      << "                   slope B, slip > 0: " << f(s.slope_B_slip_positive) << "\n"
      << "                   slope B, slip < 0: " << f(s.slope_B_slip_negative) << "\n";
  if (!s.reinforced_unbounded)
    out << "  at I_max = " << I_max << " A: reinforced " << s.reinforced_at_I_max_N
        << " N, weakened " << s.weakened_at_I_max_N << " N, ratio "
        << s.ratio_reinforced_to_weakened << "\n";
}

}  // namespace

int RunStatics(const std::string& actuator_file, bool json, std::ostream& out) {
  DualWedgeParams p;
  LoadYamlFile(actuator_file, &p);
  const WedgeStatics s = ComputeWedgeStatics(p);
  if (json) {
    nlohmann::ordered_json j{{"actuator", actuator_file},
                             {"lever_m", s.lever_m},
                             {"friction_lever_m", s.friction_lever_m},
                             {"self_locking_margin_m", s.self_locking_margin_m},
                             {"self_locking_margin_rel", s.self_locking_margin_rel},
                             {"self_locking", s.self_locking},
                             {"critical_alpha_deg", s.critical_alpha / kDeg},
                             {"kinetic", AtMu(s.kinetic)},
                             {"peak", AtMu(s.peak)}};
    out << j.dump(2) << "\n";
    return 0;
  }
  out << std::setprecision(5) << "actuator " << actuator_file << "\n"
      << "  R_wb tan α = " << s.lever_m << " m, μ_s R_cp = " << s.friction_lever_m << " m\n"
      << "  self-locking margin " << s.self_locking_margin_m << " m ("
      << 100.0 * s.self_locking_margin_rel << " %), "
      << (s.self_locking ? "SELF-LOCKING" : "not self-locking") << "; critical α = "
      << s.critical_alpha / kDeg << " deg\n";
  PrintAtMu("kinetic", s.kinetic, p.I_max, out);
  PrintAtMu("static peak", s.peak, p.I_max, out);
  return 0;
}

}  // namespace wedgeshift
