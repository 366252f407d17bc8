#pragma once
// A CSV file written one row at a time (a trajectory streamed while the run produces it), in
// the format of WriteCsv (csv.h): one header row, then the values with %.10g.
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace wedgeshift {

class CsvWriter {
 public:
  // Creates `path` and writes the header. Errors name `shown_as` (default: path), e.g. the
  // file's final name when it is written in a staging folder. Throws InputError.
  CsvWriter(const std::string& path, const std::vector<std::string>& columns,
            const std::string& shown_as = "");
  ~CsvWriter();  // closes without the checks of Close()
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // Throws InputError naming the file if the row's length differs from the header's or the
  // write failed (e.g. a full disk).
  void Row(const std::vector<double>& row);
  // Flushes and closes; throws InputError naming the file on a write error.
  void Close();
  std::size_t rows() const { return rows_; }
  const std::string& path() const { return path_; }  // as shown in messages

 private:
  std::string path_;
  std::size_t columns_ = 0, rows_ = 0;
  std::FILE* f_ = nullptr;
};

}  // namespace wedgeshift
