#pragma once
// YAML archives for the config structs of core/common/field.h: a strict reader and a writer.
//
//   Scenario s;
//   LoadYamlFile("data/scenarios/bench.yaml", &s);                  // throws InputError
//   LoadYamlFile("bench.yaml", &s, Overrides::Parse({"actuator.alpha_deg=9.5"}));
//   std::string text = ToYaml(s);   // every field, components inlined, exact round trip
//   WriteYamlFile("run/effective_config.yaml", s);
//
// Reader rules (a typo must never fall back to a default silently):
// - every key of a map must be a field of that struct (else: unknown key, did you mean,
//   allowed keys); a required field must be present (or set by an override); types are
//   checked (a quoted "5" is text, not a number); numbers must lie in the field's inclusive
//   [min, max] in key units; a Quantity is stored as value × to_si (SI);
// - a Nested field (and a NestedList element) is either a map or a string naming another YAML
//   file holding that struct, relative to the directory of the file that names it; errors in
//   that file name that file, with key paths relative to it;
// - a ProfileField is a number (constant), {time_s: [...], <value_key>: [...]} or
//   {csv: file.csv, time_column: time_s, value_column: <value_key>};
// - after a struct is read, its `void Validate(const std::string& where) const` (if it has one)
//   is called with where = "<file>: <key path>" (just "<file>" for a file's root; build key
//   messages with FieldWhere(where, "key") from core/common/parameter_path.h);
// - overrides (io/overrides.h) are applied when the reader visits the field with that full
//   path, also when the key is absent from the file and inside referenced component files; an
//   override that matches no field is an error.
// Every error is one line: "<file>: <key.path>: <what is wrong>; <what is allowed>". Values
// from an override report "--set" (or "<derived.yaml>: set") as their file and their full
// path; a component file is shown with the key that named it, "<file> (for <key.path>)", so
// one file used twice (two actuators) names the one at fault; a cross-field (Validate) error in
// a struct that an override changed says which override it was.
//
// LoadProvenance (optional output) records where each value came from, so that errors found
// after the load (model assembly: core messages start with the full key path, e.g.
// "powertrain.shift.to_gear: unknown gear '9'") can be reported against the file and key.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <fstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/overrides.h"
#include "core/common/error.h"
#include "core/common/field.h"
#include "core/common/parameter_path.h"

namespace wedgeshift {

// Where the values of one load came from (see above).
struct LoadProvenance {
  struct Entry {
    std::string full;      // key path from the root of the load, list elements by index
    std::string loc;       // "<file>: <key>" (or "<file>" for a file's root) as messages show it
    bool from_override;    // the value was given by --set or a derived scenario's set:
  };
  struct Applied {
    std::string path;      // as written
    std::string text;      // "--set a.b=1" or "set: entry a.b=1 of <derived.yaml>"
  };
  std::string root_file;
  std::vector<Entry> entries;    // in visit order; a later entry for one path wins
  std::vector<Applied> applied;  // overrides that took effect

  // Rewrites a message that starts with a full key path ("powertrain.shift.to_gear: ...") to
  // start with its file and key ("data/shifts/x.yaml (for powertrain.shift): to_gear: ..."),
  // adding the overrides that changed that part of the config; other messages get the root
  // file in front.
  std::string Locate(const std::string& message) const;
};

namespace yaml_internal {

// An override being applied during one load; `used` catches those that match no field.
struct PendingOverride {
  std::vector<std::string> segs;
  std::string path;
  std::string value;
  std::string origin;  // "" = --set
  std::string dir;
  bool used = false;
};

// "--set a.b=1" or "set: entry a.b=1 of <derived.yaml>" (messages).
std::string OverrideText(const PendingOverride& o);
// "--set" or "<derived.yaml>: set" (the file part of a message about an override's value).
std::string OverrideFile(const PendingOverride& o);

// State shared by all readers of one load (the root file and its component files).
struct LoadSession {
  explicit LoadSession(const Overrides& overrides);
  std::vector<PendingOverride> overrides;
  std::vector<std::string> known_paths;  // every field path seen, for "did you mean"
  std::vector<std::string> open_files;   // component include chain, to reject cycles
  std::vector<const PendingOverride*> applied;  // in the order they took effect
  LoadProvenance prov;
  void Record(const std::string& full, const std::string& loc, bool from_override) {
    prov.entries.push_back({full, loc, from_override});
  }
  void Apply(PendingOverride* o) {
    o->used = true;
    applied.push_back(o);
  }
  // " (value from --set a=1)" for the overrides applied since applied[first], or "".
  std::string NoteSince(std::size_t first) const;
  // Throws "<file>: unknown key in --set: '<path>' (did you mean ...?)" for the first
  // override no field took.
  void CheckAllUsed(const std::string& file) const;
};

// An override whose segs[pos...] are still to be matched below the current struct.
struct Match {
  PendingOverride* o;
  std::size_t pos;
};

// Where a field's value comes from: a file, or an override ("--set").
struct Source {
  YAML::Node node;
  std::string file;  // shown in messages
  std::string dir;   // base directory for relative file names ("" = working directory)
  std::string path;  // key path shown in messages: relative to `file`, full for --set
};
// True for the `file` of a value an override gave ("--set", "<derived.yaml>: set").
bool IsOverrideFile(const std::string& file);

std::string Loc(const Source& s);            // "<file>: <path>" or "<file>"
std::string DocText(const char* doc);        // " (<doc>)" or ""
std::string DirOf(const std::string& file);  // "" for a bare file name
std::string ResolveRelative(const std::string& dir, const std::string& name);
// Parses a whole YAML file; `context` prefixes "cannot open" messages ("" for the root) and
// `hint` ends them.
YAML::Node LoadDocument(const std::string& path, const std::string& context,
                        const std::string& hint = "");
// One line for a YAML parse error: line, column and what ("nested deeper than ... levels").
std::string ParseErrorText(const YAML::ParserException& e);
// A Nested value that is a file name: loads it (pushing it on session->open_files); `full` is
// the key path that names it (shown as "<file> (for <full>)").
Source OpenComponent(LoadSession* session, const Source& ref, const std::string& expected,
                     const std::string& full);
[[noreturn]] void ThrowType(const Source& s, const std::string& expected, const char* doc);
bool HasNameField(const std::vector<std::string>& text_keys);

template <class S, class = void>
struct HasValidate : std::false_type {};
template <class S, class = void>
struct HasAnyValidate : std::false_type {};
template <class S>
struct HasAnyValidate<S, std::void_t<decltype(std::declval<S&>().Validate(
                             std::declval<const std::string&>()))>> : std::true_type {};
template <class S>
struct HasValidate<S, std::void_t<decltype(std::declval<const S&>().Validate(
                          std::declval<const std::string&>()))>> : std::true_type {};

// Collects the keys of a struct (and which of them are Text fields).
class KeyCollector {
 public:
  static constexpr bool kListsAllKeys = true;
  std::vector<std::string> keys;
  std::vector<std::string> text_keys;
  void Visit(const Text& f) {
    keys.push_back(f.key);
    text_keys.push_back(f.key);
  }
  // A Choice called `name` (a shift phase's) names its list element too.
  void Visit(const Choice& f) {
    keys.push_back(f.key);
    if (std::string(f.key) == "name") text_keys.push_back(f.key);
  }
  template <class F>
  void Visit(const F& f) {
    keys.push_back(f.key);
  }
};

class YamlReader {
 public:
  // `full` is the key path from the root of the whole load (what overrides address); `alias`
  // the same path with list elements by name ("" when there is none); `partial` lets
  // required keys be absent (an absent optional group that overrides reach into).
  YamlReader(LoadSession* session, Source src, std::string full, std::string alias,
             std::vector<Match> matches, bool partial)
      : session_(session),
        src_(std::move(src)),
        full_(std::move(full)),
        alias_(std::move(alias)),
        matches_(std::move(matches)),
        partial_(partial) {}

  template <class S>
  void Read(S* out) {
    KeyCollector kc;
    out->Serialize(&kc);
    CheckKeys(kc.keys);
    const std::size_t first_override = session_->applied.size();
    out->Serialize(this);
    static_assert(HasValidate<S>::value || !HasAnyValidate<S>::value,
                  "Validate(const std::string& where) must be a const member function");
    if constexpr (HasValidate<S>::value) {
      try {
        out->Validate(Loc(src_));
      } catch (const InputError& e) {
        // A cross-field check fails in a file's struct: say which override changed it.
        throw InputError(std::string(e.what()) + session_->NoteSince(first_override));
      }
    }
  }

  WEDGESHIFT_FIELD_VISITS()  // core/common/field.h: one Visit per field descriptor
  // A section the scenario's kind does not read (core/common/field.h NoKeys).
  void Visit(const Nested<NoKeys>& f);

  template <class S>
  void Visit(const Nested<S>& f) {
    KeyCollector kc;
    f.value->Serialize(&kc);
    const std::string expected =
        "a map of keys (" + JoinList(kc.keys) + ") or the name of a YAML file holding them";
    const std::string full = JoinKey(full_, f.key);
    const std::string alias = alias_.empty() ? std::string() : JoinKey(alias_, f.key);
    std::vector<Match> deeper = Deeper(f.key);
    Source s;
    if (Take(f.key, f.required, expected, f.doc, &s)) {
      ReadStruct(s, full, alias, std::move(deeper), expected, f.doc, false, f.value);
    } else if (!deeper.empty()) {
      // Absent optional group that overrides reach into: start from the struct's defaults.
      Source empty{YAML::Node(YAML::NodeType::Map), src_.file, src_.dir,
                   JoinKey(src_.path, f.key)};
      YamlReader sub(session_, empty, full, alias, std::move(deeper), true);
      sub.Read(f.value);
    }
  }

  template <class S>
  void Visit(const NestedList<S>& f) {
    S proto{};
    KeyCollector kc;
    proto.Serialize(&kc);
    const bool named = HasNameField(kc.text_keys);
    const std::string expected = "a list of maps of keys (" + JoinList(kc.keys) +
                                 ") or of names of YAML files holding them";
    const std::string element_expected =
        "a map of keys (" + JoinList(kc.keys) + ") or the name of a YAML file holding them";
    const std::string full = JoinKey(full_, f.key);
    const std::string alias = alias_.empty() ? full : JoinKey(alias_, f.key);
    const std::vector<Match> deeper = Deeper(f.key);  // segs[pos] selects the element
    Source s;
    if (Take(f.key, f.required, expected, f.doc, &s)) {
      if (!s.node.IsSequence()) ThrowType(s, expected, f.doc);
      f.value->assign(s.node.size(), S{});
      for (std::size_t i = 0; i < s.node.size(); ++i) {
        Source e{s.node[i], s.file, s.dir, IndexKey(s.path, i)};
        ReadElement(e, full, alias, i, named, deeper, element_expected, f.doc, false,
                    &(*f.value)[i]);
      }
    } else if (!deeper.empty()) {
      for (std::size_t i = 0; i < f.value->size(); ++i) {
        Source e{YAML::Node(YAML::NodeType::Map), src_.file, src_.dir,
                 IndexKey(JoinKey(src_.path, f.key), i)};
        ReadElement(e, full, alias, i, named, deeper, element_expected, f.doc, true,
                    &(*f.value)[i]);
      }
    }
  }

 private:
  // Finds the value of `key`: an override for exactly this path, else the file's value.
  // Returns false if absent; throws if absent and required (unless partial).
  bool Take(const char* key, bool required, const std::string& expected, const char* doc,
            Source* out);
  // Overrides that continue below `key`, advanced past it.
  std::vector<Match> Deeper(const char* key) const;
  void CheckKeys(const std::vector<std::string>& allowed) const;
  // An element's name for by-name override paths: the `name` key of its map.
  static std::string PeekName(const Source& s);
  // Splits overrides addressing list element (index, name): the one replacing the whole
  // element (if any) goes to *exact, the deeper ones are returned.
  std::vector<Match> ElementMatches(const std::vector<Match>& list_matches, std::size_t index,
                                    const std::string& name, PendingOverride** exact) const;
  Source OverrideSource(const PendingOverride& o, const std::string& full) const;

  template <class S>
  void ReadStruct(const Source& s, const std::string& full, const std::string& alias,
                  std::vector<Match> matches, const std::string& expected, const char* doc,
                  bool partial, S* out) {
    if (s.node.IsScalar()) {
      Source c = OpenComponent(session_, s, expected, full);
      session_->Record(full, Loc(c), false);
      struct Pop {
        LoadSession* session;
        ~Pop() { session->open_files.pop_back(); }
      } pop{session_};
      YamlReader sub(session_, c, full, alias, std::move(matches), false);
      sub.Read(out);
      return;
    }
    if (!s.node.IsMap()) ThrowType(s, expected, doc);
    session_->Record(full, Loc(s), IsOverrideFile(s.file));
    YamlReader sub(session_, s, full, alias, std::move(matches), partial);
    sub.Read(out);
  }

  template <class S>
  void ReadElement(Source e, const std::string& list_full, const std::string& list_alias,
                   std::size_t i, bool named, const std::vector<Match>& list_matches,
                   const std::string& expected, const char* doc, bool partial, S* out) {
    std::string name;
    if (named) {
      name = partial ? parameter_path_internal::ElementName(out) : PeekName(e);
      if (name.empty() && !partial && e.node.IsScalar()) {
        // A component file: its name is inside it.
        Source c = OpenComponent(session_, e, expected, IndexKey(list_full, i));
        session_->open_files.pop_back();
        name = PeekName(c);
      }
    }
    const std::string full = IndexKey(list_full, i);
    const std::string alias = name.empty() ? std::string() : JoinKey(list_alias, name);
    session_->known_paths.push_back(full);
    if (!alias.empty()) session_->known_paths.push_back(alias);
    PendingOverride* exact = nullptr;
    std::vector<Match> matches = ElementMatches(list_matches, i, name, &exact);
    if (exact != nullptr) {
      ReadStruct(OverrideSource(*exact, full), full, alias, std::move(matches), expected, doc,
                 false, out);
    } else if (partial) {
      if (matches.empty()) return;
      YamlReader sub(session_, e, full, alias, std::move(matches), true);
      sub.Read(out);
    } else {
      ReadStruct(e, full, alias, std::move(matches), expected, doc, false, out);
    }
  }

  LoadSession* session_;
  Source src_;
  std::string full_;
  std::string alias_;
  std::vector<Match> matches_;
  bool partial_;
};

// Emits every field of a struct in key units (round-trip exact), components inlined.
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter* e) : e_(e) {}

  template <class S>
  void WriteStruct(S* s) {
    *e_ << YAML::BeginMap;
    s->Serialize(this);
    *e_ << YAML::EndMap;
  }

  WEDGESHIFT_FIELD_VISITS()  // core/common/field.h: one Visit per field descriptor

  template <class S>
  void Visit(const Nested<S>& f) {
    *e_ << YAML::Key << f.key << YAML::Value;
    WriteStruct(f.value);
  }
  void Visit(const Nested<NoKeys>&) {}  // a section the scenario's kind does not use
  template <class S>
  void Visit(const NestedList<S>& f) {
    *e_ << YAML::Key << f.key << YAML::Value;
    if (f.value->empty()) {
      *e_ << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
      return;
    }
    *e_ << YAML::BeginSeq;
    for (S& element : *f.value) WriteStruct(&element);
    *e_ << YAML::EndSeq;
  }

 private:
  YAML::Emitter* e_;
};

}  // namespace yaml_internal

// Reads *out from a parsed YAML document; `file` is used in messages and as the base for
// relative component/CSV file names.
template <class S>
void LoadYamlNode(const YAML::Node& node, const std::string& file, S* out,
                  const Overrides& overrides = {}, LoadProvenance* provenance = nullptr) {
  using namespace yaml_internal;
  LoadSession session(overrides);
  session.prov.root_file = file;
  session.Record("", file, false);
  session.open_files.push_back(ResolveRelative("", file));
  std::vector<Match> all;
  for (PendingOverride& o : session.overrides) all.push_back(Match{&o, 0});
  try {
    YamlReader reader(&session, Source{node, file, DirOf(file), ""}, "", "", std::move(all),
                      false);
    reader.Read(out);
  } catch (const YAML::Exception& e) {
    // Conversions are checked before they are made; this is a safety net.
    throw InputError(file + ": " + e.what());
  }
  session.CheckAllUsed(file);
  if (provenance != nullptr) {
    for (const PendingOverride* o : session.applied)
      session.prov.applied.push_back({o->path, OverrideText(*o)});
    *provenance = std::move(session.prov);
  }
}

template <class S>
void LoadYamlFile(const std::string& path, S* out, const Overrides& overrides = {},
                  LoadProvenance* provenance = nullptr) {
  LoadYamlNode(yaml_internal::LoadDocument(path, ""), path, out, overrides, provenance);
}

// YAML text held in memory (tests, configs embedded in studies); `file` as for LoadYamlNode.
template <class S>
void LoadYamlString(const std::string& text, const std::string& file, S* out,
                    const Overrides& overrides = {}) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file + ": " + yaml_internal::ParseErrorText(e));
  }
  LoadYamlNode(node, file, out, overrides);
}

// Every field, component files inlined, values in key units with round-trip precision, so
// that loading the text reproduces `s` exactly.
template <class S>
std::string ToYaml(const S& s) {
  S copy = s;  // Serialize() is non-const
  YAML::Emitter e;
  e.SetIndent(2);
  yaml_internal::YamlWriter writer(&e);
  writer.WriteStruct(&copy);
  return std::string(e.c_str()) + "\n";
}

template <class S>
void WriteYamlFile(const std::string& path, const S& s) {
  const std::string text = ToYaml(s);
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write YAML file");
  out << text;
  out.close();
  if (!out) throw InputError(path + ": error while writing YAML file");
}

}  // namespace wedgeshift
