#include "io/key_reference.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace wedgeshift {
namespace key_reference_internal {
namespace {

// A list default short enough for a table cell; longer ones are summarised by their size
// (an engine map's grid has no place in a key reference).
constexpr std::size_t kMaxListedNumbers = 8;

// A number's default in key units; NaN is a struct's "not given" (e.g. a factor that falls
// back to another). A default written in SI (50 * kRpm) need not map back onto the key-unit
// number a person would type, so it is shown to 15 digits: 50, not 50.00000000000001.
std::string Default(double si, double to_si) {
  if (std::isnan(si)) return "none";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", ToKeyUnits(si, to_si));
  return FormatNumber(std::strtod(buf, nullptr));
}

std::string Numbers(const std::vector<double>& si, double to_si) {
  std::string s = "[";
  for (std::size_t i = 0; i < si.size(); ++i) {
    if (i > 0) s += ", ";
    s += Default(si[i], to_si);
  }
  return s + "]";
}

std::string Words(const std::vector<std::string>& words) {
  std::string s = "[";
  for (std::size_t i = 0; i < words.size(); ++i) s += (i > 0 ? ", " : "") + words[i];
  return s + "]";
}

std::string Code(const std::string& s) { return "`" + s + "`"; }

}  // namespace

void KeyLister::Add(const char* key, std::string type, std::string range,
                    std::string default_value, bool required, const char* doc) {
  rows_->push_back(KeyRow{JoinKey(prefix_, key), std::move(type), std::move(range),
                          required ? std::string() : std::move(default_value), required,
                          doc != nullptr ? doc : ""});
}

std::string KeyLister::ListDefault(std::size_t size) {
  return size == 0 ? "[]" : std::to_string(size) + " entries";
}

// Ranges are in the key's own unit, its suffix (io/yaml_archive.h), so the range shows no
// unit of its own: a suffix read back as a unit can mislead (`margin_min` is not minutes).
void KeyLister::Visit(const Quantity& f) {
  Add(f.key, "number", RangeText(f.min, f.max, ""), Default(*f.value, f.to_si), f.required,
      f.doc);
}

void KeyLister::Visit(const Count& f) {
  Add(f.key, "integer", RangeText(f.min, f.max, ""), std::to_string(*f.value), f.required,
      f.doc);
}

void KeyLister::Visit(const Flag& f) {
  Add(f.key, "true or false", "", *f.value ? "true" : "false", f.required, f.doc);
}

void KeyLister::Visit(const Text& f) {
  Add(f.key, "text", "", f.value->empty() ? "\"\"" : Code(*f.value), f.required, f.doc);
}

void KeyLister::Visit(const Choice& f) {
  std::string type = "one of ";
  for (std::size_t i = 0; i < f.allowed.size(); ++i)
    type += (i > 0 ? ", " : "") + Code(f.allowed[i]);
  Add(f.key, type, "", f.value->empty() ? "\"\"" : Code(*f.value), f.required, f.doc);
}

void KeyLister::Visit(const Series& f) {
  std::string range = RangeText(f.min, f.max, "");
  if (f.min_size > 1) range += ", at least " + std::to_string(f.min_size) + " values";
  const std::string def = f.value->size() <= kMaxListedNumbers
                              ? Numbers(*f.value, f.to_si)
                              : std::to_string(f.value->size()) + " values";
  Add(f.key, "list of numbers", range, def, f.required, f.doc);
}

void KeyLister::Visit(const Grid& f) {
  std::size_t n = 0;
  for (const std::vector<double>& row : *f.value) n += row.size();
  std::string def;
  if (f.value->empty()) {
    def = "[]";
  } else if (n <= kMaxListedNumbers) {
    for (const std::vector<double>& row : *f.value)
      def += (def.empty() ? "" : ", ") + Numbers(row, f.to_si);
    def = "[" + def + "]";
  } else {
    def = std::to_string(f.value->size()) + " rows";
  }
  Add(f.key, "list of rows of numbers (rows of equal length)",
      RangeText(f.min, f.max, ""), def, f.required, f.doc);
}

void KeyLister::Visit(const TextList& f) {
  Add(f.key, "list of words", "", Words(*f.value), f.required, f.doc);
}

void KeyLister::Visit(const OverrideMap& f) {
  Add(f.key, "map of dotted parameter key: value (as --set key=value)", "",
      f.value->empty() ? "{}" : Words(*f.value), f.required, f.doc);
}

void KeyLister::Visit(const ProfileField& f) {
  // The three forms the reader takes (io/yaml_archive.h): a constant, inline knots, a CSV.
  const std::string type = std::string("profile: a number, {time_s: [...], ") + f.value_key +
                           ": [...]} or {csv: FILE, time_column, value_column}";
  const Profile& p = *f.value;
  std::string def;
  if (p.time.size() == 1 && p.value.size() == 1)
    def = Default(p.value[0], f.to_si);
  else
    def = std::to_string(p.time.size()) + " knots";
  // The values are in the unit of value_key's suffix; the key itself has none.
  Add(f.key, type, RangeText(f.min, f.max, "") + " " + f.value_key, def, f.required, f.doc);
}

}  // namespace key_reference_internal

namespace {

// One table cell: `|` would end the cell and a line break the row.
std::string Cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

}  // namespace

std::string KeyTableMarkdown(const std::vector<KeyRow>& rows) {
  std::ostringstream o;
  o << "| key | type | range | default | required | description |\n"
    << "|---|---|---|---|---|---|\n";
  for (const KeyRow& r : rows) {
    o << "| `" << Cell(r.key) << "` | " << Cell(r.type) << " | " << Cell(r.range) << " | "
      << Cell(r.default_value) << " | " << (r.required ? "yes" : "no") << " | " << Cell(r.doc)
      << " |\n";
  }
  return o.str();
}

}  // namespace wedgeshift
