#include "io/csv_writer.h"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "core/common/error.h"

namespace wedgeshift {

namespace {

void AppendNumber(std::string* out, double v) {
  if (std::isnan(v)) {
    *out += "nan";
    return;
  }
  if (std::isinf(v)) {
    *out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buf[32];  // the longest shortest form, "-2.2250738585072014e-308", has 24 characters
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
}

void AppendText(std::string* out, const std::string& s) {
  *out += '"';
  for (char c : s) {
    if (c == '"') *out += '"';
    *out += c;
  }
  *out += '"';
}

std::string Why() { return std::strerror(errno); }

}  // namespace

std::string FormatCsvNumber(double v) {
  std::string s;
  AppendNumber(&s, v);
  return s;
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns,
                     const std::string& shown_as, bool replace_atomically)
    : path_(shown_as.empty() ? path : shown_as), final_path_(path), columns_(columns.size()) {
  if (replace_atomically) tmp_path_ = path + ".tmp-" + std::to_string(::getpid());
  const std::string& open = tmp_path_.empty() ? path : tmp_path_;
  f_ = std::fopen(open.c_str(), "w");
  if (f_ == nullptr) throw InputError(path_ + ": cannot write CSV file (" + Why() + ")");
  for (std::size_t j = 0; j < columns.size(); ++j) {
    if (j) line_ += ',';
    line_ += columns[j];
  }
  line_ += '\n';
  if (std::fputs(line_.c_str(), f_) == EOF)
    throw InputError(path_ + ": error while writing CSV file (" + Why() + ")");
}

CsvWriter::~CsvWriter() {
  if (f_ == nullptr) return;
  std::fclose(f_);
  if (!tmp_path_.empty()) std::remove(tmp_path_.c_str());  // not closed: the old file stays
}

void CsvWriter::EndRow(std::size_t cells) {
  if (f_ == nullptr) throw InputError(path_ + ": CSV file already closed");
  if (cells != columns_)
    throw InputError(path_ + ": row " + std::to_string(rows_) + " has " + std::to_string(cells) +
                     " values for " + std::to_string(columns_) + " columns");
  line_ += '\n';
  if (std::fwrite(line_.data(), 1, line_.size(), f_) != line_.size() || std::ferror(f_))
    throw InputError(path_ + ": error while writing CSV file (" + Why() + ")");
  ++rows_;
}

void CsvWriter::Row(const std::vector<double>& row) {
  line_.clear();
  for (std::size_t j = 0; j < row.size(); ++j) {
    if (j) line_ += ',';
    AppendNumber(&line_, row[j]);
  }
  EndRow(row.size());
}

void CsvWriter::MixedRow(const std::vector<CsvCell>& row) {
  line_.clear();
  for (std::size_t j = 0; j < row.size(); ++j) {
    if (j) line_ += ',';
    if (const double* v = std::get_if<double>(&row[j])) AppendNumber(&line_, *v);
    else AppendText(&line_, std::get<std::string>(row[j]));
  }
  EndRow(row.size());
}

void CsvWriter::Close() {
  if (f_ == nullptr) return;
  const bool bad = std::ferror(f_) != 0;
  const int rc = std::fclose(f_);
  f_ = nullptr;
  if (bad || rc != 0) {
    const std::string why = Why();
    if (!tmp_path_.empty()) std::remove(tmp_path_.c_str());
    throw InputError(path_ + ": error while writing CSV file (" + why + ")");
  }
  if (!tmp_path_.empty() && std::rename(tmp_path_.c_str(), final_path_.c_str()) != 0) {
    const std::string why = Why();
    std::remove(tmp_path_.c_str());
    throw InputError(path_ + ": cannot replace the file: " + why);
  }
}

}  // namespace wedgeshift
