#include "io/csv.h"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "io/csv_writer.h"
#include "io/input_file.h"
#include "io/text.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

namespace {

// Splits at commas outside double quotes (a quoted "a,b" stays one cell; "" inside quotes is a
// quote). The quotes are kept here and removed by Unquote, so a header can tell them apart.
std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"') {
      quoted = !quoted;
      cell += c;
    } else if (c == ',' && !quoted) {
      cells.push_back(TrimBlanks(cell));
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(TrimBlanks(cell));
  return cells;
}

std::string Unquote(const std::string& s) {
  if (s.size() < 2 || s.front() != '"' || s.back() != '"') return s;
  std::string out;
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    out += s[i];
    if (s[i] == '"' && s[i + 1] == '"') ++i;
  }
  return out;
}

// Locale-independent (strtod reads "1.5" as 1 under a decimal-comma locale).
bool ParseNumber(const std::string& c, double* v) {
  const char* b = c.data();
  const char* e = b + c.size();
  if (b != e && *b == '+') ++b;
  const std::from_chars_result r = std::from_chars(b, e, *v, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(*v);
}

std::string Line(const std::string& file, int line) {
  return file + ": line " + std::to_string(line);
}

}  // namespace

bool CsvTable::HasColumn(const std::string& name) const {
  for (const std::string& c : columns)
    if (c == name) return true;
  return false;
}

std::size_t CsvTable::ColumnIndex(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw InputError(file + ": no column '" + name + "'" + DidYouMean(name, columns) +
                   "; columns: " + JoinList(columns));
}

std::vector<double> CsvTable::Column(const std::string& name) const {
  const std::size_t j = ColumnIndex(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(r[j]);
  return out;
}

void CsvTable::CheckStrictlyIncreasing(const std::string& name) const {
  const std::size_t j = ColumnIndex(name);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (!(rows[i][j] > rows[i - 1][j])) {
      const bool dup = rows[i][j] == rows[i - 1][j];
      throw InputError(Line(file, lines[i]) + ": " + name + " " + FormatNumber(rows[i][j]) +
                       (dup ? " repeats" : " goes back from") + " " +
                       FormatNumber(rows[i - 1][j]) + " on line " +
                       std::to_string(lines[i - 1]) + "; " + name +
                       " must be strictly increasing");
    }
  }
}

CsvTable ReadCsv(const std::string& path) {
  // A device, FIFO, folder or huge file is refused before the read (a missing file keeps the
  // open error below).
  if (::access(path.c_str(), F_OK) == 0) CheckInputFile(path, "a CSV file", kMaxLogFileBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open CSV file (" + std::strerror(errno) + ")");
  CsvTable t;
  t.file = path;
  std::string raw;
  int line_no = 0;
  bool have_header = false;
  while (std::getline(in, raw)) {
    ++line_no;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (line_no == 1 && raw.compare(0, 3, "\xEF\xBB\xBF") == 0) raw.erase(0, 3);  // UTF-8 BOM
    const std::string trimmed = TrimBlanks(raw);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    std::vector<std::string> cells = SplitCells(raw);
    if (!have_header) {
      for (std::size_t j = 0; j < cells.size(); ++j) {
        const std::string name = Unquote(cells[j]);
        if (name.empty())
          throw InputError(Line(path, line_no) + ": header column " + std::to_string(j + 1) +
                           " has no name; the first row must name every column");
        if (t.HasColumn(name))
          throw InputError(Line(path, line_no) + ": column '" + name +
                           "' appears twice in the header");
        t.columns.push_back(name);
      }
      have_header = true;
      continue;
    }
    if (cells.size() != t.columns.size())
      throw InputError(Line(path, line_no) + ": has " + std::to_string(cells.size()) +
                       " cells, the header has " + std::to_string(t.columns.size()) + " (" +
                       JoinList(t.columns) + ")");
    std::vector<double> row(cells.size());
    for (std::size_t j = 0; j < cells.size(); ++j) {
      const std::string c = Unquote(cells[j]);
      double v = 0.0;
      if (c.empty() || !ParseNumber(c, &v))
        throw InputError(Line(path, line_no) + ": column " + t.columns[j] + ": " +
                         (c.empty() ? std::string("empty cell") : "'" + c + "' is not a finite number") +
                         "; every cell must be a number");
      row[j] = v;
    }
    t.rows.push_back(std::move(row));
    t.lines.push_back(line_no);
  }
  if (!have_header)
    throw InputError(path + ": empty CSV file; expected a header row of column names");
  return t;
}

void WriteCsv(const std::string& path, const std::vector<std::string>& columns,
              const std::vector<std::vector<double>>& rows) {
  CsvWriter w(path, columns);
  for (const auto& row : rows) {
    if (row.size() != columns.size())
      throw InputError(path + ": row " + std::to_string(w.rows()) + " has " +
                       std::to_string(row.size()) + " values for " +
                       std::to_string(columns.size()) + " columns (" + JoinList(columns) + ")");
    w.Row(row);
  }
  w.Close();
}

}  // namespace wedgeshift
