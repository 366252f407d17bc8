#pragma once
// `wedgeshift paper`: runs the paper's scenarios (a)-(g) from data/scenarios, writes their run
// folders and one HTML report, and prints each headline number of MODEL.md §7 beside ours.
#include <ostream>
#include <string>

namespace wedgeshift {

// The data folder `paper` reads: `given` when not empty, else the first that holds scenarios/
// of ./data, <dir of argv0>/../share/wedgeshift/data (installed) and the source tree's data/
// (WEDGESHIFT_SOURCE_DATA_DIR), so the command works from any working directory. Throws
// InputError naming --data and the folders tried when none does.
std::string PaperDataDir(const std::string& given, const char* argv0);

int RunPaper(const std::string& data_dir, const std::string& out_dir, std::ostream& out);

}  // namespace wedgeshift
