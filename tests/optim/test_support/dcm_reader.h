#pragma once
// The tests' own ASAM DCM 2.0 reader (tests/optim/optimise_cli_test.cc, all_shifts_batch_test.cc):
// FESTWERT name / WERT v / END; KENNLINIE name n / ST/X ... / WERT ... / END; KENNFELD name nx ny
// / ST/X ... / then per row ST/Y y and WERT ... / END; EINHEIT_X/_Y/_W; "*" comments. Written
// independently of optim/dcm.cc, so a block the writer gets wrong does not read back.
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace wedgeshift {
namespace dcm_reader {

struct DcmBlock {
  std::string kind;
  std::size_t nx = 0, ny = 0;       // as declared on the KENNLINIE/KENNFELD line
  std::vector<double> x, y, w;      // w: all values, row after row for a KENNFELD
  std::string unit_x, unit_y, unit_w;
};

// `duplicates` (optional): the labels that occur more than once (a DCM label must be unique).
inline std::map<std::string, DcmBlock> ReadDcm(const std::string& text, std::string* format,
                                               std::vector<std::string>* duplicates = nullptr) {
  std::map<std::string, DcmBlock> out;
  std::istringstream in(text);
  std::string line;
  DcmBlock* cur = nullptr;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '*') continue;
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "KONSERVIERUNG_FORMAT") {
      ls >> *format;
    } else if (tag == "KENNLINIE" || tag == "FESTWERT" || tag == "KENNFELD") {
      std::string name;
      ls >> name;
      if (out.count(name) && duplicates) duplicates->push_back(name);
      cur = &out[name];
      *cur = DcmBlock{};
      cur->kind = tag;
      ls >> cur->nx >> cur->ny;
    } else if (tag == "END") {
      cur = nullptr;
    } else if (cur && (tag == "ST/X" || tag == "WERT" || tag == "ST/Y")) {
      double v;
      while (ls >> v) (tag == "WERT" ? cur->w : tag == "ST/X" ? cur->x : cur->y).push_back(v);
    } else if (cur && tag == "EINHEIT_X") {
      ls >> cur->unit_x;
    } else if (cur && tag == "EINHEIT_Y") {
      ls >> cur->unit_y;
    } else if (cur && tag == "EINHEIT_W") {
      ls >> cur->unit_w;
    }
  }
  return out;
}

}  // namespace dcm_reader
}  // namespace wedgeshift
