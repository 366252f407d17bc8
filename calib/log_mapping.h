#pragma once
// A log and its mapping file: log column -> model signal, value = raw × scale + offset, so a
// test engineer maps their names and units once:
//
//   # bench_mapping.yaml
//   time:     {column: "Zeit [ms]", scale: 1.0e-3}          # -> time_s
//   signals:
//     current_A: {column: "Motor_I [mA]", scale: 1.0e-3}
//     F_n_N:     {column: "Kraft [kN]", scale: 1000, offset: 0}
//
// Model signal names are the trajectory columns of the model (`wedgeshift simulate` writes
// them), in those columns' units. Loading checks what a broken log breaks: time stamps that go
// back or repeat, a mapped column that is missing, cells that are not numbers (one-line errors
// naming file, column and row). Gaps (empty or NaN cells) are kept as NaN and reported; a dead
// sensor (all missing, or constant) is flagged with a one-line note (the fit names it when
// it is a fitted signal; a constant command is not a dead sensor).
#include <string>
#include <utility>
#include <vector>

namespace wedgeshift {

struct ColumnMap {
  std::string column;   // header name in the log
  double scale = 1.0;   // model value = raw × scale + offset
  double offset = 0.0;
};

struct LogMapping {
  std::string file;  // the mapping file, for messages
  ColumnMap time;    // -> time_s
  std::vector<std::pair<std::string, ColumnMap>> signals;  // model signal name -> column
  const ColumnMap* Find(const std::string& signal) const;
};

// Throws InputError "<file>: <key>: ..." for a missing or malformed entry.
LogMapping LoadLogMapping(const std::string& path);

struct GapRange {
  double t0, t1;     // s, first and last missing sample's time
  int row0, row1;    // 1-based data rows
};

struct LogSignal {
  std::string name;               // model signal
  std::string column;             // log column
  std::vector<double> value;      // model units, NaN = gap
  std::size_t missing = 0;        // NaN cells
  std::vector<GapRange> gaps;     // runs of NaN cells
  bool dead = false;              // all missing or constant
  std::string dead_note;          // one line naming file, column and why (when dead)
};

struct MappedLog {
  std::string file;
  std::vector<double> time;       // s, strictly increasing
  std::vector<LogSignal> signals; // in the order asked for
  std::vector<std::string> warnings;  // gaps and dead sensors, one line each
  const LogSignal& Signal(const std::string& name) const;  // must be loaded
};

// Reads `log_file` and the columns of `wanted` signals (model names; each must be in the
// mapping: else an InputError naming the mapping file and the signal).
MappedLog LoadMappedLog(const std::string& log_file, const LogMapping& mapping,
                        const std::vector<std::string>& wanted);

}  // namespace wedgeshift
