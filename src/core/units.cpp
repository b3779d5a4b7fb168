// Unit-suffix parsing: one table of (dimension, suffix, factor to SI) drives parsing and help.
#include "core/units.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string_view>

namespace pstac::units {

using config::Dim;

namespace {

struct Unit {
  Dim dim;
  std::string_view suffix;
  double to_si;
  bool listed; // shown in accepted_suffixes; the micro-sign spellings are aliases of "u"
};

constexpr double pi = std::numbers::pi;

constexpr std::array units_table{
    Unit{Dim::Length, "m", 1.0, true},
    Unit{Dim::Length, "mm", 1e-3, true},
    Unit{Dim::Length, "um", 1e-6, true},
    Unit{Dim::Length, "\u00b5m", 1e-6, false}, // micro sign
    Unit{Dim::Length, "\u03bcm", 1e-6, false}, // Greek mu
    Unit{Dim::Time, "s", 1.0, true},
    Unit{Dim::Time, "ms", 1e-3, true},
    Unit{Dim::Time, "us", 1e-6, true},
    Unit{Dim::Time, "\u00b5s", 1e-6, false},
    Unit{Dim::Time, "\u03bcs", 1e-6, false},
    Unit{Dim::Mass, "kg", 1.0, true},
    Unit{Dim::Mass, "g", 1e-3, true},
    Unit{Dim::Force, "N", 1.0, true},
    Unit{Dim::Force, "mN", 1e-3, true},
    Unit{Dim::Pressure, "Pa", 1.0, true},
    Unit{Dim::Pressure, "kPa", 1e3, true},
    Unit{Dim::Pressure, "MPa", 1e6, true},
    Unit{Dim::Pressure, "GPa", 1e9, true},
    Unit{Dim::Angle, "rad", 1.0, true},
    Unit{Dim::Angle, "deg", pi / 180.0, true},
    Unit{Dim::AngularVelocity, "rad/s", 1.0, true},
    Unit{Dim::AngularVelocity, "rpm", 2.0 * pi / 60.0, true},
    Unit{Dim::Velocity, "m/s", 1.0, true},
    Unit{Dim::Velocity, "mm/s", 1e-3, true},
    Unit{Dim::Density, "kg/m3", 1.0, true},
    Unit{Dim::Acceleration, "m/s2", 1.0, true},
    Unit{Dim::Energy, "J", 1.0, true},
    Unit{Dim::SurfaceEnergy, "J/m2", 1.0, true},
    Unit{Dim::EnergyDensity, "J/m3", 1.0, true},
    Unit{Dim::Frequency, "1/s", 1.0, true},
    Unit{Dim::Frequency, "Hz", 1.0, true},
    Unit{Dim::Viscosity, "Pa.s", 1.0, true},
    Unit{Dim::Viscosity, "mPa.s", 1e-3, true},
    Unit{Dim::Viscosity, "cP", 1e-3, true},
    Unit{Dim::Torque, "N.m", 1.0, true},
    Unit{Dim::Torque, "mN.m", 1e-3, true},
    Unit{Dim::MomentOfInertia, "kg.m2", 1.0, true},
    Unit{Dim::MomentOfInertia, "g.cm2", 1e-7, true},
};

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Length of the leading decimal number ([+-]digits[.digits][e[+-]digits]); 0 if none.
// Written by hand because strtod would also take "inf", "nan" and hex floats.
std::size_t number_length(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  }
  if (digits == 0) return 0;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    if (j < s.size() && is_digit(s[j])) {
      while (j < s.size() && is_digit(s[j])) ++j;
      i = j;
    }
  }
  return i;
}

const Unit* find_unit(Dim dim, std::string_view suffix) {
  for (const auto& u : units_table)
    if (u.dim == dim && u.suffix == suffix) return &u;
  return nullptr;
}

const Unit* find_any_unit(std::string_view suffix) {
  for (const auto& u : units_table)
    if (u.suffix == suffix) return &u;
  return nullptr;
}

// "a length (m, mm, um)" or "a plain number (no unit)".
std::string expectation(Dim dim) {
  if (dim == Dim::None) return "a plain number (no unit)";
  return dim_name(dim) + " (" + accepted_suffixes(dim) + ")";
}

} // namespace

std::optional<double> parse(const std::string& text, Dim dim, std::string& error) {
  const std::string_view s = trim(text);
  if (s.empty()) {
    error = "empty value, expected " + expectation(dim);
    return std::nullopt;
  }
  const std::size_t n = number_length(s);
  if (n == 0) {
    error = "expected " + expectation(dim) + ", got '" + std::string(s) + "'";
    return std::nullopt;
  }
  // from_chars rejects a leading '+', so skip it.
  const std::size_t start = s.front() == '+' ? 1 : 0;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data() + start, s.data() + n, value);
  if (ec != std::errc() || ptr != s.data() + n || !std::isfinite(value)) {
    error = "number '" + std::string(s.substr(0, n)) + "' is out of the representable range";
    return std::nullopt;
  }
  const std::string_view suffix = trim(s.substr(n));
  if (suffix.empty()) return value;
  if (const Unit* u = find_unit(dim, suffix)) return value * u->to_si;
  const std::string got(suffix);
  // "1.2.3" or "5,6" is a malformed number rather than a unit.
  const auto first = static_cast<unsigned char>(suffix.front());
  if (!find_any_unit(suffix) && first < 0x80 && !std::isalpha(first)) {
    error = "expected " + expectation(dim) + ", got '" + std::string(s) + "'";
  } else if (find_any_unit(suffix) || dim == Dim::None) {
    error = "expected " + expectation(dim) + ", got unit '" + got + "'";
  } else {
    error = "unknown unit '" + got + "' for " + dim_name(dim) + "; use " + accepted_suffixes(dim);
  }
  return std::nullopt;
}

std::string si_name(Dim dim) {
  if (dim == Dim::None) return "-";
  for (const auto& u : units_table)
    if (u.dim == dim && u.to_si == 1.0) return std::string(u.suffix);
  return "?";
}

std::string accepted_suffixes(Dim dim) {
  std::string out;
  for (const auto& u : units_table) {
    if (u.dim != dim || !u.listed) continue;
    if (!out.empty()) out += ", ";
    out += u.suffix;
  }
  return out;
}

std::string dim_name(Dim dim) {
  switch (dim) {
  case Dim::None:
    return "a plain number";
  case Dim::Length:
    return "a length";
  case Dim::Time:
    return "a time";
  case Dim::Mass:
    return "a mass";
  case Dim::Force:
    return "a force";
  case Dim::Pressure:
    return "a pressure";
  case Dim::Angle:
    return "an angle";
  case Dim::AngularVelocity:
    return "an angular velocity";
  case Dim::Velocity:
    return "a velocity";
  case Dim::Density:
    return "a density";
  case Dim::Acceleration:
    return "an acceleration";
  case Dim::Energy:
    return "an energy";
  case Dim::SurfaceEnergy:
    return "a surface energy";
  case Dim::EnergyDensity:
    return "an energy density";
  case Dim::Frequency:
    return "a frequency";
  case Dim::Viscosity:
    return "a dynamic viscosity";
  case Dim::Torque:
    return "a torque";
  case Dim::MomentOfInertia:
    return "a moment of inertia";
  }
  return "a quantity";
}

} // namespace pstac::units
