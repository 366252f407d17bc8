// The DCM export writes every value in its key's unit (issue 21 §6: a planted bug wrote the
// profile values in SI and passed every test, because the shipped calibrations' pressure
// profiles are all zero and current and force are SI already). Read back here: a pressure
// profile in Pa comes out in bar, in the single calibration's KENNLINIE and in the maps'
// KENNFELD; the rpm thresholds in rpm.
#include "optim/dcm.h"

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace wedgeshift {
namespace {

// The numbers after "WERT" of the block whose header line starts with `kind label`.
std::vector<double> BlockValues(const std::string& dcm, const std::string& kind, const std::string& label) {
  std::istringstream in(dcm);
  std::string line;
  bool inside = false;
  std::vector<double> w;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (!inside) {
      std::string name;
      ls >> name;
      inside = tag == kind && name == label;
      continue;
    }
    if (tag == "END") return w;
    if (tag == "WERT")
      for (double v; ls >> v;) w.push_back(v);
  }
  ADD_FAILURE() << kind << " " << label << " not found in\n" << dcm;
  return w;
}

ShiftCalibration Hydraulic(double scale) {
  ShiftCalibration c;
  c.name = "up12";
  c.kind = "upshift";
  c.slip_threshold = 80.0 * M_PI / 30.0;  // 80 rpm
  ShiftPhase p;
  p.name = "torque";
  p.duration = 0.2;
  p.oncoming_pressure = Profile{{0.0, 0.05, 0.2}, {0.0, 5.0e5 * scale, 1.2e6 * scale}};  // Pa
  p.oncoming_current = Profile{{0.0, 0.1}, {1.0, 2.5}};                                    // A
  c.phases.push_back(p);
  return c;
}

TEST(Dcm, ProfileValuesAreWrittenInTheKeysUnit) {
  const std::string dcm = CalibrationDcm(Hydraulic(1.0), {});
  const std::vector<double> bar = BlockValues(dcm, "KENNLINIE", "up12.torque.oncoming_pressure");
  ASSERT_EQ(bar.size(), 3u);
  EXPECT_DOUBLE_EQ(bar[0], 0.0);
  EXPECT_DOUBLE_EQ(bar[1], 5.0);   // 5e5 Pa
  EXPECT_DOUBLE_EQ(bar[2], 12.0);  // 1.2e6 Pa
  const std::vector<double> amp = BlockValues(dcm, "KENNLINIE", "up12.torque.oncoming_current");
  EXPECT_EQ(amp, (std::vector<double>{1.0, 2.5}));
  EXPECT_NEAR(BlockValues(dcm, "FESTWERT", "up12.slip_threshold").at(0), 80.0, 1e-9);  // rpm
}

TEST(Dcm, MapValuesOverThrottleAreWrittenInTheKeysUnit) {
  const std::string dcm =
      CalibrationMapsDcmBlocks("up12_map", {Hydraulic(1.0), Hydraulic(2.0)}, {15.0, 50.0});
  std::vector<double> bar;
  // The KENNFELD of the pressure knots: whatever its label layout, its values are in bar.
  std::istringstream in(dcm);
  std::string line, label;
  while (std::getline(in, line))
    if (line.rfind("KENNFELD ", 0) == 0 && line.find("oncoming_pressure ") != std::string::npos) {
      std::istringstream ls(line);
      std::string tag;
      ls >> tag >> label;
      break;
    }
  ASSERT_FALSE(label.empty()) << dcm;
  bar = BlockValues(dcm, "KENNFELD", label);
  ASSERT_EQ(bar.size(), 6u) << dcm;
  double max_bar = 0.0;
  for (double v : bar) max_bar = std::max(max_bar, v);
  EXPECT_DOUBLE_EQ(max_bar, 24.0) << "1.2e6 Pa x 2 is 24 bar";
}

}  // namespace
}  // namespace wedgeshift
