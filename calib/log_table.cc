#include "calib/log_table.h"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "io/input_file.h"
#include "core/common/error.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

namespace {

std::string Trim(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const std::size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// Counts `c` outside double quotes.
std::size_t CountUnquoted(const std::string& line, char c) {
  std::size_t n = 0;
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    else if (ch == c && !quoted) ++n;
  }
  return n;
}

}  // namespace

bool SplitLogLine(const std::string& line, char sep, std::vector<std::string>* cells) {
  cells->clear();
  std::string cell;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
      was_quoted = true;
    } else if (c == sep) {
      cells->push_back(was_quoted ? cell : Trim(cell));
      cell.clear();
      was_quoted = false;
    } else if (!(was_quoted && (c == ' ' || c == '\t'))) {
      cell += c;
    }
  }
  if (quoted) return false;
  cells->push_back(was_quoted ? cell : Trim(cell));
  return true;
}

bool ParseLogNumber(const std::string& raw, bool decimal_comma, double* value) {
  const std::string s = Trim(raw);
  if (s.empty() || s == "NaN" || s == "nan" || s == "NAN" || s == "NA") {
    *value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  std::string t = s;
  if (decimal_comma) {
    // One decimal comma at most; a '.' would then be a thousands separator we do not guess.
    const std::size_t comma = t.find(',');
    if (comma != std::string::npos) {
      if (t.find(',', comma + 1) != std::string::npos || t.find('.') != std::string::npos)
        return false;
      t[comma] = '.';
    }
  }
  const char* b = t.data();
  const char* e = b + t.size();
  if (*b == '+') ++b;  // from_chars takes no '+'
  double v = 0.0;
  const std::from_chars_result r = std::from_chars(b, e, v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

std::size_t LogTable::ColumnIndex(const std::string& name, const std::string& why) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw InputError(file + ": no column '" + name + "'" + why + DidYouMean(name, columns) +
                   "; columns: " + JoinList(columns));
}

std::string LogTable::Where(std::size_t column, std::size_t row) const {
  return file + ": column '" + columns[column] + "', row " + std::to_string(row + 1) +
         " (line " + std::to_string(lines[row]) + ")";
}

std::vector<double> LogTable::ParseColumn(std::size_t column) const {
  std::vector<double> out(rows());
  const bool decimal_comma = separator == ';';
  for (std::size_t r = 0; r < rows(); ++r) {
    if (!ParseLogNumber(cells[r][column], decimal_comma, &out[r]))
      throw InputError(Where(column, r) + ": '" + cells[r][column] +
                       "' is not a number; allowed: a number with " +
                       (decimal_comma ? "a decimal comma or point" : "a decimal point") +
                       ", or an empty cell / NaN for a gap");
  }
  return out;
}

LogTable ReadLogTable(const std::string& path) {
  // A device, FIFO, folder or huge file is refused before the read (a missing file keeps the
  // open error below).
  if (::access(path.c_str(), F_OK) == 0) CheckInputFile(path, "a CSV log", kMaxLogFileBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open log file (" + std::strerror(errno) + ")");
  LogTable t;
  t.file = path;
  std::string raw;
  int line_no = 0;
  bool have_header = false;
  std::vector<std::string> cells;
  while (std::getline(in, raw)) {
    ++line_no;
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (line_no == 1 && raw.compare(0, 3, "\xEF\xBB\xBF") == 0) raw.erase(0, 3);
    const std::string trimmed = Trim(raw);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    if (!have_header) {
      // Semicolons in the header (outside quotes) mean a ';'-separated, decimal-comma export.
      t.separator = CountUnquoted(raw, ';') > 0 ? ';' : (CountUnquoted(raw, '\t') > 0 &&
                                                         CountUnquoted(raw, ',') == 0 ? '\t' : ',');
    }
    if (!SplitLogLine(raw, t.separator, &cells))
      throw InputError(path + ": line " + std::to_string(line_no) +
                       ": a quoted field is not closed; quotes must pair up within one line");
    if (!have_header) {
      for (std::size_t j = 0; j < cells.size(); ++j) {
        if (cells[j].empty())
          throw InputError(path + ": line " + std::to_string(line_no) + ": header column " +
                           std::to_string(j + 1) + " has no name; the first row must name every "
                           "column");
        for (std::size_t k = 0; k < j; ++k)
          if (cells[k] == cells[j])
            throw InputError(path + ": line " + std::to_string(line_no) + ": column '" +
                             cells[j] + "' appears twice in the header");
      }
      t.columns = cells;
      have_header = true;
      continue;
    }
    if (cells.size() != t.columns.size())
      throw InputError(path + ": row " + std::to_string(t.cells.size() + 1) + " (line " +
                       std::to_string(line_no) + ") has " + std::to_string(cells.size()) +
                       " cells, the header has " + std::to_string(t.columns.size()) +
                       " (separator '" + std::string(1, t.separator) + "')");
    t.cells.push_back(cells);
    t.lines.push_back(line_no);
  }
  if (!have_header)
    throw InputError(path + ": empty log file; expected a header row of column names");
  if (t.cells.empty()) throw InputError(path + ": the log has a header but no data rows");
  return t;
}

}  // namespace wedgeshift
