#pragma once
// Strict numeric CSV: one header row of column names, comma separated, every cell a finite
// number. Blank lines and lines starting with '#' are skipped. Used for profile inputs
// (ProfileField {csv: ...}) and results; logs with gaps or odd units go through the log
// mapping of the calibration tools, not through here.
#include <cstddef>
#include <string>
#include <vector>

namespace wedgeshift {

struct CsvTable {
  std::string file;                       // as given to ReadCsv, for messages
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  // rows[i].size() == columns.size()
  std::vector<int> lines;                 // 1-based source line of each row

  bool HasColumn(const std::string& name) const;
  // Index of a column; throws InputError "<file>: no column '<name>' (did you mean ...?);
  // columns: a, b, c".
  std::size_t ColumnIndex(const std::string& name) const;
  std::vector<double> Column(const std::string& name) const;
  // Throws InputError "<file>: line <n>: <name> <v> is not after <prev> on line <m> ..."
  // unless the column is strictly increasing (a time column).
  void CheckStrictlyIncreasing(const std::string& name) const;
};

// Throws InputError naming the file, the line and the column of the first bad cell.
CsvTable ReadCsv(const std::string& path);

// Writes a header and the rows through CsvWriter (csv_writer.h: shortest round-trip numbers).
// Throws InputError if the file cannot be written or a row's length differs from the header's.
void WriteCsv(const std::string& path, const std::vector<std::string>& columns,
              const std::vector<std::vector<double>>& rows);

}  // namespace wedgeshift
