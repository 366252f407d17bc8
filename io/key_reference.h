#pragma once
// The key reference of a file format, generated from its Serialize(Archive*) descriptions
// (core/common/field.h): one row per key, with its full dotted path (unit suffix included),
// type, allowed range, default, whether it is required, and its doc string. The rows come
// from the same descriptors the strict reader (io/yaml_archive.h) checks, so the reference
// cannot drift from what a file may hold:
//
//   std::vector<KeyRow> rows = ListKeys<Scenario>();
//   std::string md = KeyTableMarkdown(rows);      // docs/keys/scenario.md
//
// Like the reader's key check, the lister visits every branch of a Serialize() that branches
// on a value (Scenario's `kind`, a shift's `kind: none`): kListsAllKeys. Elements of a list
// are shown as `list[].key`; a nested section can also be the name of a YAML file holding it.
#include <string>
#include <utility>
#include <vector>

#include "core/common/field.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

struct KeyRow {
  std::string key;            // full path: "powertrain.engine.J_e_kgm2", "phases[].name"
  std::string type;           // "number", "integer", "text", "one of `a`, `b`", "section", ...
  std::string range;          // "[0.5, 45]" in the key's units (its suffix), "" when none
  std::string default_value;  // in key units; "" for a required key, "none" for NaN (unset)
  bool required = true;
  std::string doc;
};

namespace key_reference_internal {

class KeyLister {
 public:
  static constexpr bool kListsAllKeys = true;
  KeyLister(std::string prefix, std::vector<KeyRow>* rows)
      : prefix_(std::move(prefix)), rows_(rows) {}

  WEDGESHIFT_FIELD_VISITS()  // core/common/field.h: one Visit per field descriptor
  void Visit(const Nested<NoKeys>&) {}  // never visited with kListsAllKeys; no keys anyway

  template <class S>
  void Visit(const Nested<S>& f) {
    Add(f.key, "section: a map, or the name of a YAML file holding it", "",
        f.required ? "" : "(the keys below)", f.required, f.doc);
    KeyLister sub(JoinKey(prefix_, f.key), rows_);
    f.value->Serialize(&sub);
  }

  template <class S>
  void Visit(const NestedList<S>& f) {
    Add(f.key, "list of sections (maps, or names of YAML files holding them)", "",
        f.required ? "" : ListDefault(f.value->size()), f.required, f.doc);
    S proto{};  // an element's defaults are those of a fresh element
    KeyLister sub(JoinKey(prefix_, f.key) + "[]", rows_);
    proto.Serialize(&sub);
  }

 private:
  void Add(const char* key, std::string type, std::string range, std::string default_value,
           bool required, const char* doc);
  static std::string ListDefault(std::size_t size);

  std::string prefix_;
  std::vector<KeyRow>* rows_;
};

}  // namespace key_reference_internal

// Every key of the file format whose root struct is S, in the order Serialize() lists them;
// defaults are those of a default-constructed S.
template <class S>
std::vector<KeyRow> ListKeys() {
  S root = S();  // value-initialised: a member without a default initialiser reads 0
  std::vector<KeyRow> rows;
  key_reference_internal::KeyLister lister("", &rows);
  root.Serialize(&lister);
  return rows;
}

// A Markdown table of the rows: | key | type | range | default | required | description |,
// with `|` in any cell escaped so the table stays one row per key.
std::string KeyTableMarkdown(const std::vector<KeyRow>& rows);

}  // namespace wedgeshift
