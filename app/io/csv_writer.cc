#include "app/io/csv_writer.h"

#include <cerrno>
#include <cstring>

#include "core/common/error.h"

namespace wedgeshift {

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns,
                     const std::string& shown_as)
    : path_(shown_as.empty() ? path : shown_as), columns_(columns.size()) {
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr)
    throw InputError(path_ + ": cannot write CSV file (" + std::strerror(errno) + ")");
  for (std::size_t j = 0; j < columns.size(); ++j)
    std::fprintf(f_, "%s%s", j ? "," : "", columns[j].c_str());
  std::fputc('\n', f_);
}

CsvWriter::~CsvWriter() {
  if (f_) std::fclose(f_);
}

void CsvWriter::Row(const std::vector<double>& row) {
  if (f_ == nullptr) throw InputError(path_ + ": CSV file already closed");
  if (row.size() != columns_)
    throw InputError(path_ + ": row " + std::to_string(rows_) + " has " +
                     std::to_string(row.size()) + " values for " + std::to_string(columns_) +
                     " columns");
  for (std::size_t j = 0; j < row.size(); ++j)
    std::fprintf(f_, "%s%.10g", j ? "," : "", row[j]);
  if (std::fputc('\n', f_) == EOF || std::ferror(f_))
    throw InputError(path_ + ": error while writing CSV file (" + std::strerror(errno) + ")");
  ++rows_;
}

void CsvWriter::Close() {
  if (f_ == nullptr) return;
  const bool bad = std::ferror(f_) != 0;
  const int rc = std::fclose(f_);
  f_ = nullptr;
  if (bad || rc != 0)
    throw InputError(path_ + ": error while writing CSV file (" + std::strerror(errno) + ")");
}

}  // namespace wedgeshift
