// Typed configuration schema: sections and keys with type, unit, default, range and help.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace pstac::config {

enum class Type { Real, Integer, Bool, String, Choice, Vec3, Path };

// The physical dimension of a Real/Vec3 key: which unit suffixes it accepts and its SI unit.
enum class Dim {
  None,            // dimensionless; no suffix allowed
  Length,          // m, mm, um
  Time,            // s, ms, us
  Mass,            // kg, g
  Force,           // N, mN
  Pressure,        // Pa, kPa, MPa, GPa
  Angle,           // rad, deg  (SI: rad)
  AngularVelocity, // rad/s, rpm
  Velocity,        // m/s, mm/s
  Density,         // kg/m3
  Acceleration,    // m/s2
  Energy,          // J
  SurfaceEnergy,   // J/m2
  EnergyDensity,   // J/m3
  Frequency,       // 1/s (rates: particles per second etc.)
  Viscosity,       // Pa.s, mPa.s, cP (dynamic viscosity)
  Torque,          // N.m, mN.m
  MomentOfInertia  // kg.m2, g.cm2
};

struct KeySpec {
  std::string name;
  Type type = Type::Real;
  Dim dim = Dim::None;
  std::string default_value; // text as a user would write it; empty + !required = no default
  bool required = false;
  double min = -std::numeric_limits<double>::infinity(); // inclusive bounds, in SI
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices; // for Type::Choice
  std::string help;
  // Type::Path only: the file must exist (checked at load time, relative to the file that
  // set the value).
  bool must_exist = false;
};

// A section is either fixed ("simulation") or a family ("material" matches [material.glass]).
struct SectionSpec {
  std::string name;
  bool family = false;    // [name.INSTANCE] sections, any number of them
  int instance_parts = 1; // how many dotted parts name an instance ([contact.a.b] has 2)
  bool required = false;
  std::string help;
  std::vector<KeySpec> keys;

  const KeySpec* find_key(const std::string& key) const; // nullptr when absent
};

struct Schema {
  std::string scenario; // value of [run] scenario
  std::string help;
  std::vector<SectionSpec> sections;

  SectionSpec& section(const std::string& name); // adds it if missing
  // By spec name ("material") or by a written section name ("material.glass").
  const SectionSpec* find_section(const std::string& name) const;
  // Only written section names: a fixed section by its name, or a family instance with
  // exactly instance_parts non-empty parts after "family."; `instance` gets "glass" or
  // "glass.steel". A bare family name ("material") does not match.
  const SectionSpec* match(const std::string& written, std::string* instance = nullptr) const;
};

// Type name used in messages and help ("real", "integer", "vec3").
std::string type_name(Type type);

} // namespace pstac::config
