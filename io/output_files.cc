#include "io/output_files.h"

#include <fstream>

#include "core/common/error.h"

namespace wedgeshift {

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream o(path);
  if (!o) throw InputError(path + ": cannot write");
  o << text;
  o.close();
  if (!o) throw InputError(path + ": error while writing");
}

std::string HtmlEscape(const std::string& s) {
  std::string r;
  r.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      case '\'': r += "&#39;"; break;
      default: r += c;
    }
  }
  return r;
}

}  // namespace wedgeshift
