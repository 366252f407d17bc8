#include "optim/dcm.h"

#include <cstdio>
#include <sstream>

#include "core/common/parameter_path.h"

namespace wedgeshift {
namespace {

// %.17g: the DCM reads back to the same doubles.
std::string Num(double v) { return FormatNumber(v); }

std::string Quote(const std::string& s) {
  std::string q;
  for (char c : s) q += c == '"' ? '\'' : c;
  return "\"" + q + "\"";
}

// "ST/X" / "WERT" lines, at most 6 numbers per line (as INCA writes them).
void Values(std::ostringstream& o, const char* tag, const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); i += 6) {
    o << "   " << tag;
    for (std::size_t k = i; k < v.size() && k < i + 6; ++k) o << "   " << Num(v[k]);
    o << "\n";
  }
}

struct DcmProfile {
  const char* key;
  const char* unit;
  double to_si;
  const char* what;
  const Profile* p;
};

std::vector<DcmProfile> Profiles(const ShiftPhase& ph) {
  return {{"oncoming_force", "N", 1.0, "desired on-coming F_n (position tracking)", &ph.oncoming_force},
          {"offgoing_force", "N", 1.0, "desired off-going F_n (position tracking)", &ph.offgoing_force},
          {"oncoming_current", "A", 1.0, "on-coming motor current (Slope A sign)", &ph.oncoming_current},
          {"offgoing_current", "A", 1.0, "off-going motor current (Slope A sign)", &ph.offgoing_current},
          {"oncoming_pressure", "bar", kBar, "on-coming piston pressure", &ph.oncoming_pressure},
          {"offgoing_pressure", "bar", kBar, "off-going piston pressure", &ph.offgoing_pressure}};
}

bool IsDefault(const Profile& p) { return p.time.size() == 1 && p.value[0] == 0.0; }

void Festwert(std::ostringstream& o, const std::string& name, const std::string& langname,
              const std::string& unit, double v) {
  o << "FESTWERT " << name << "\n   LANGNAME " << Quote(langname) << "\n   EINHEIT_W "
    << Quote(unit) << "\n   WERT " << Num(v) << "\nEND\n\n";
}

}  // namespace

std::string DcmHeader(const DcmOptions& opt) {
  std::ostringstream o;
  std::istringstream lines(opt.comment);
  std::string line;
  while (std::getline(lines, line)) o << "* " << line << "\n";
  o << "\nKONSERVIERUNG_FORMAT 2.0\n\n";
  return o.str();
}

std::string CalibrationDcmBlocks(const ShiftCalibration& c) {
  std::ostringstream o;
  const std::string n = c.name;
  o << "* " << n << ": " << c.kind << " " << c.from_gear << " -> " << c.to_gear << ", control "
    << c.control << "\n\n";
  Festwert(o, n + ".time_limit", "on-coming clutch must lock within this time", "s", c.time_limit);
  Festwert(o, n + ".slip_threshold", "on-coming slip that ends the inertia phase", "rpm",
           ToKeyUnits(c.slip_threshold, kRpm));
  Festwert(o, n + ".lock_slip", "slip below which a clutch sticks", "rpm",
           ToKeyUnits(c.lock_slip, kRpm));
  Festwert(o, n + ".current_limit", "motor current limit (0: the actuator's I_max)", "A",
           c.current_limit);
  if (c.control == "position") {
    Festwert(o, n + ".tracking.Kp", "position tracking proportional gain", "A/rad", c.tracking.Kp);
    Festwert(o, n + ".tracking.Ki", "position tracking integral gain", "A/(rad s)", c.tracking.Ki);
    Festwert(o, n + ".tracking.Kd", "position tracking rate gain", "A s/rad", c.tracking.Kd);
  }
  for (const ShiftPhase& ph : c.phases) {
    Festwert(o, n + "." + ph.name + ".duration",
             ph.name + " phase length" +
                 (ph.end_when == "duration" ? std::string() : " (maximum; ends on " + ph.end_when + ")"),
             "s", ph.duration);
    for (const DcmProfile& r : Profiles(ph)) {
      if (IsDefault(*r.p)) continue;
      std::vector<double> v;
      for (double x : r.p->value) v.push_back(ToKeyUnits(x, r.to_si));
      o << "KENNLINIE " << n << "." << ph.name << "." << r.key << " " << r.p->time.size() << "\n"
        << "   LANGNAME " << Quote(std::string(r.what) + ", " + ph.name + " phase, over time from the phase start") << "\n"
        << "   EINHEIT_X \"s\"\n   EINHEIT_W " << Quote(r.unit) << "\n";
      Values(o, "ST/X", r.p->time);
      Values(o, "WERT", v);
      o << "END\n\n";
    }
  }
  return o.str();
}

std::string CalibrationDcm(const ShiftCalibration& c, const DcmOptions& opt) {
  return DcmHeader(opt) + CalibrationDcmBlocks(c);
}

std::string CalibrationMapsDcmBlocks(const std::string& name,
                                     const std::vector<ShiftCalibration>& cs,
                                     const std::vector<double>& throttle) {
  std::ostringstream o;
  if (cs.empty()) return "";
  o << "* " << name << ": maps over throttle (" << cs.size() << " operating points)\n\n";
  const ShiftCalibration& c0 = cs[0];
  // The calibration-wide thresholds over throttle (a kick-down's slip threshold may differ).
  struct Scalar {
    const char* key;
    const char* what;
    const char* unit;
    double (*get)(const ShiftCalibration&);
  };
  const Scalar scalars[] = {
      {"time_limit", "on-coming clutch must lock within this time, over throttle", "s",
       [](const ShiftCalibration& c) { return c.time_limit; }},
      {"slip_threshold", "on-coming slip that ends the inertia phase, over throttle", "rpm",
       [](const ShiftCalibration& c) { return ToKeyUnits(c.slip_threshold, kRpm); }},
      {"lock_slip", "slip below which a clutch sticks, over throttle", "rpm",
       [](const ShiftCalibration& c) { return ToKeyUnits(c.lock_slip, kRpm); }},
  };
  for (const Scalar& sc : scalars) {
    std::vector<double> v;
    for (const ShiftCalibration& c : cs) v.push_back(sc.get(c));
    o << "KENNLINIE " << name << "." << sc.key << " " << cs.size() << "\n   LANGNAME "
      << Quote(sc.what) << "\n   EINHEIT_X \"%\"\n   EINHEIT_W " << Quote(sc.unit) << "\n";
    Values(o, "ST/X", throttle);
    Values(o, "WERT", v);
    o << "END\n\n";
  }
  for (std::size_t p = 0; p < c0.phases.size(); ++p) {
    const std::string ph = c0.phases[p].name;
    std::vector<double> d;
    for (const ShiftCalibration& c : cs) d.push_back(c.phases[p].duration);
    o << "KENNLINIE " << name << "." << ph << ".duration " << cs.size()
      << "\n   LANGNAME " << Quote(ph + " phase length over throttle")
      << "\n   EINHEIT_X \"%\"\n   EINHEIT_W \"s\"\n";
    Values(o, "ST/X", throttle);
    Values(o, "WERT", d);
    o << "END\n\n";
    const std::vector<DcmProfile> r0 = Profiles(c0.phases[p]);
    for (std::size_t k = 0; k < r0.size(); ++k) {
      if (IsDefault(*r0[k].p)) continue;
      const std::size_t nx = r0[k].p->time.size();
      bool same = true;
      for (const ShiftCalibration& c : cs) same = same && Profiles(c.phases[p])[k].p->time.size() == nx;
      if (!same) continue;
      std::vector<double> idx;
      for (std::size_t i = 0; i < nx; ++i) idx.push_back(static_cast<double>(i));
      for (int pass = 0; pass < 2; ++pass) {
        const bool times = pass == 1;
        o << "KENNFELD " << name << "." << ph << "." << r0[k].key << (times ? ".time" : "") << " "
          << nx << " " << cs.size() << "\n   LANGNAME "
          << Quote(std::string(r0[k].what) + (times ? ": knot times" : ": knot values") +
                   ", " + ph + " phase; X = knot index, Y = throttle")
          << "\n   EINHEIT_X \"-\"\n   EINHEIT_Y \"%\"\n   EINHEIT_W "
          << Quote(times ? "s" : r0[k].unit) << "\n";
        Values(o, "ST/X", idx);
        for (std::size_t j = 0; j < cs.size(); ++j) {
          const Profile* pr = Profiles(cs[j].phases[p])[k].p;
          std::vector<double> v;
          for (std::size_t i = 0; i < nx; ++i)
            v.push_back(times ? pr->time[i] : ToKeyUnits(pr->value[i], r0[k].to_si));
          o << "   ST/Y   " << Num(throttle[j]) << "\n";
          Values(o, "WERT", v);
        }
        o << "END\n\n";
      }
    }
  }
  return o.str();
}

}  // namespace wedgeshift
