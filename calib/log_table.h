#pragma once
// The calibration log reader: CSV as bench and dyno tools export it. Unlike io/csv.h (the
// strict numeric tables of profile inputs) a log may have
//   - ';' or ',' separators (detected from the header row), decimal commas when ';' separates,
//   - quoted fields ("Motor_I [mA]", "1,25", "a ""quoted"" word"),
//   - columns that are not numbers at all (status text): only the columns a mapping file
//     asks for are parsed (ParseColumn),
//   - gaps: empty cells and NaN are kept as NaN and counted, not rejected.
// Numbers are parsed with std::from_chars, so the process locale cannot change them.
// Every error is one line naming the file, the column and the data row (1-based, the header
// is row 0) with its line number in the file.
#include <cstddef>
#include <string>
#include <vector>

namespace wedgeshift {

struct LogTable {
  std::string file;                            // as given, for messages
  char separator = ',';
  std::vector<std::string> columns;            // header names, unquoted and trimmed
  std::vector<std::vector<std::string>> cells; // cells[row][column], unquoted and trimmed
  std::vector<int> lines;                      // 1-based file line of each data row

  std::size_t rows() const { return cells.size(); }
  // Index of a column; throws InputError "<file>: no column '<name>'<why>(did you mean ...?);
  // columns: ..." (`why` says who asked for it, e.g. " (mapped to current_A in m.yaml)").
  std::size_t ColumnIndex(const std::string& name, const std::string& why = "") const;
  // "<file>: column '<name>', row <r> (line <l>)" for messages.
  std::string Where(std::size_t column, std::size_t row) const;
  // The column as numbers: empty cells and NaN/nan/NA give NaN (a gap); anything else that is
  // not a finite number is an InputError naming file, column and row.
  std::vector<double> ParseColumn(std::size_t column) const;
};

// Reads the whole file (header row first; blank lines and lines starting with '#' skipped; a
// UTF-8 BOM and CR line ends accepted). Throws InputError for an unreadable or empty file, an
// unterminated quote, a header with an empty or repeated name, or a row whose cell count
// differs from the header's.
LogTable ReadLogTable(const std::string& path);

// One cell as a number, locale-independent: optional sign, digits with '.' (or ',' when
// `decimal_comma`) as decimal point, optional exponent. Returns false when it is not one.
// Empty, "NaN", "nan", "NA" give NaN and true.
bool ParseLogNumber(const std::string& cell, bool decimal_comma, double* value);

// Splits one CSV line at `sep`, honouring double quotes ("" inside quotes is one quote).
// Returns false on an unterminated quote.
bool SplitLogLine(const std::string& line, char sep, std::vector<std::string>* cells);

}  // namespace wedgeshift
