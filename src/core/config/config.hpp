// Config: validated, unit-converted values of one run, read on rank 0 and broadcast to all ranks.
#pragma once

#include "core/config/schema.hpp"
#include "core/vec3.hpp"

#include <map>
#include <mpi.h>
#include <set>
#include <string>
#include <vector>

namespace pstac::config {

struct Location {
  std::string file;
  int line = 0; // 0: default value (file "") or --set override (file "--set")
};

// One key's value after validation. `text` is what the user wrote (or the default);
// the typed fields hold it converted to SI.
struct Value {
  std::string text;
  Location where;
  double real = 0.0;
  long long integer = 0;
  bool boolean = false;
  Vec3 vec;
  bool from_default = false;
  Type type = Type::String; // of the key's spec, so accessors and describe() can check it
  Dim dim = Dim::None;
  // What string() returns: for Type::Path the path resolved against the directory of the
  // file that set it (the main config file's for defaults, the working directory for --set);
  // for every other type the text itself.
  std::string str;
};

class Config {
public:
  // Section names are the full dotted name as written: "simulation", "material.glass",
  // "contact.glass.glass". Accessors throw InputError naming the key when it is missing.
  double real(const std::string& section, const std::string& key) const;
  // For the keys whose 0 means "derive it": the value where it is > 0, else `derived`.
  double real_or(const std::string& section, const std::string& key, double derived) const;
  long long integer(const std::string& section, const std::string& key) const;
  bool boolean(const std::string& section, const std::string& key) const;
  const std::string& string(const std::string& section, const std::string& key) const;
  Vec3 vec3(const std::string& section, const std::string& key) const;
  bool has(const std::string& section, const std::string& key) const; // set by user or default
  bool user_set(const std::string& section, const std::string& key) const;
  const Value& value(const std::string& section, const std::string& key) const;
  // "file:line: [section] key" where the user set it (the config file for a default), for errors.
  std::string where(const std::string& section, const std::string& key) const;

  // Instances of a family, in file order: instances("material") -> {"glass", "steel"};
  // instances("contact") -> {"glass.glass", "glass.steel"}.
  std::vector<std::string> instances(const std::string& family) const;
  // True for sections written by the user and for absent fixed sections filled with defaults.
  bool has_section(const std::string& section) const;
  // True only when the user wrote the section (a [header] or a --set naming it).
  bool section_given(const std::string& section) const;

  const std::string& scenario() const { return scenario_; }
  const std::string& source_file() const { return source_file_; }

  // The effective configuration as INI text (every key, defaults included, SI comments).
  std::string effective_ini() const;
  // Human-readable "section.key = value   # unit, from file:line" table for --check.
  std::string describe() const;

  // Serialisation used for the MPI broadcast.
  std::string serialize() const;
  static Config deserialize(const std::string& data);

  // Filled by the loader.
  std::string scenario_;
  std::string source_file_;
  std::vector<std::string> section_order_;
  std::map<std::string, std::map<std::string, Value>> values_;
  std::map<std::string, std::vector<std::string>> key_order_;
  std::map<std::string, std::vector<std::string>> instances_; // family -> instance names
  std::set<std::string> given_sections_;                      // written in a file or named by --set
};

// Resolves which schema applies: reads [run] scenario from the file (after includes and
// overrides), and asks the registry for that scenario's schema.
using SchemaLookup = const Schema* (*)(const std::string& scenario);

// Reads `path` on rank 0 (following `include = other.ini` lines, relative to the including
// file), applies `overrides` ("section.key=value", later wins), validates against the schema,
// converts units and broadcasts the result. On any error every rank throws the same
// InputError (message names file:line, section, key and what was expected).
Config load(const std::string& path, const std::vector<std::string>& overrides, SchemaLookup lookup,
            MPI_Comm comm);

// The same, with the scenario names `lookup` knows, listed when the file names an unknown one.
Config load(const std::string& path, const std::vector<std::string>& overrides, SchemaLookup lookup,
            const std::vector<std::string>& known, MPI_Comm comm);

// The same, picking the schema whose `scenario` matches from a list of schemas.
Config load(const std::string& path, const std::vector<std::string>& overrides,
            const std::vector<const Schema*>& registry, MPI_Comm comm);

// Validation only, no MPI (used by load on rank 0 and by unit tests).
Config load_local(const std::string& path, const std::vector<std::string>& overrides,
                  SchemaLookup lookup);
Config load_local(const std::string& path, const std::vector<std::string>& overrides,
                  SchemaLookup lookup, const std::vector<std::string>& known);
Config load_local(const std::string& path, const std::vector<std::string>& overrides,
                  const std::vector<const Schema*>& registry);

// Every key of a schema with type, unit, default, range and help (for --help-config),
// as plain text or as Markdown (docs/config-reference.md).
std::string schema_help_text(const Schema& schema);
std::string schema_help_markdown(const Schema& schema);

// A whole reference document: title, units table and every schema's keys.
std::string reference_markdown(const std::vector<const Schema*>& schemas);

} // namespace pstac::config
