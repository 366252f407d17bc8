#pragma once
// The one CSV writer: a header row, then rows written one at a time (a trajectory streamed
// while the run produces it, a table of text and numbers). Numbers are written with the
// shortest text that reads back to the same double (std::to_chars), so ReadCsv (csv.h) gets
// every value bit for bit; %.10g lost up to 7 digits. Non-finite values are written as
// nan / inf / -inf (spreadsheets and pandas read them; ReadCsv rejects them).
#include <cstddef>
#include <cstdio>
#include <string>
#include <variant>
#include <vector>

namespace wedgeshift {

// The shortest round-trip text of v: 0.1 -> "0.1", 1/3 -> "0.3333333333333333", 1e22 -> "1e+22".
std::string FormatCsvNumber(double v);

// A cell of a mixed row: a number (written as FormatCsvNumber) or a text (always written in
// double quotes, a quote inside doubled, so a reader never takes it for a number).
using CsvCell = std::variant<double, std::string>;

class CsvWriter {
 public:
  // Creates `path` and writes the header. Errors name `shown_as` (default: path), e.g. the
  // file's final name when it is written in a staging folder. With `replace_atomically`, the
  // rows go to a temporary file next to `path` that Close() renames onto it, so a reader
  // sees the old file or the whole new one (the destructor without Close() removes it).
  // Throws InputError.
  CsvWriter(const std::string& path, const std::vector<std::string>& columns,
            const std::string& shown_as = "", bool replace_atomically = false);
  ~CsvWriter();  // closes without the checks of Close()
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // Throws InputError naming the file if the row's length differs from the header's or the
  // write failed (e.g. a full disk).
  void Row(const std::vector<double>& row);
  void MixedRow(const std::vector<CsvCell>& row);
  // Flushes and closes (and renames, see the constructor); throws InputError naming the file
  // on a write error.
  void Close();
  std::size_t rows() const { return rows_; }
  const std::string& path() const { return path_; }  // as shown in messages

 private:
  void EndRow(std::size_t cells);

  std::string path_, final_path_, tmp_path_;  // tmp_path_ empty unless replace_atomically
  std::size_t columns_ = 0, rows_ = 0;
  std::FILE* f_ = nullptr;
  std::string line_;
};

}  // namespace wedgeshift
