// Fuzz target: the strict CSV reader (profile inputs, trajectories read by `report`). The
// input is the file's bytes, in an in-memory file.
// Promised: InputError, or a table whose rows all have the header's width and finite cells,
// each row with its source line; column look-ups and the time-column check either pass or
// throw InputError.
#include <cmath>

#include "io/csv.h"
#include "tests/fuzz/fuzz_support.h"

using namespace wedgeshift;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fuzz::MemFile file(fuzz::AsText(data, size));
  CsvTable t;
  try {
    t = ReadCsv(file.path());
  } catch (const InputError&) {
    return 0;
  }
  WEDGESHIFT_FUZZ_CHECK(!t.columns.empty());
  WEDGESHIFT_FUZZ_CHECK(t.lines.size() == t.rows.size());
  int previous_line = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    WEDGESHIFT_FUZZ_CHECK(t.rows[i].size() == t.columns.size());
    for (double v : t.rows[i]) WEDGESHIFT_FUZZ_CHECK(std::isfinite(v));
    WEDGESHIFT_FUZZ_CHECK(t.lines[i] > previous_line);
    previous_line = t.lines[i];
  }
  for (const std::string& c : t.columns) {
    WEDGESHIFT_FUZZ_CHECK(t.HasColumn(c));
    WEDGESHIFT_FUZZ_CHECK(t.Column(c).size() == t.rows.size());
    try {
      t.CheckStrictlyIncreasing(c);
    } catch (const InputError&) {
    }
  }
  try {
    t.ColumnIndex("time_s");
  } catch (const InputError&) {
  }
  return 0;
}
