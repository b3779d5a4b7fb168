#include "io/measured_data.hpp"

#include "core/error.hpp"
#include "io/csv_read.hpp"

#include <charconv>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace pstac::io {

namespace {

constexpr std::string_view kFormatLine = "pstac measured data v1";

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return std::string(s.substr(first, last - first + 1));
}

struct UnitDef {
  const char* name;
  double factor;
  const char* si;
};

// Units bench instruments report in; the list is short on purpose so a typo fails loudly.
constexpr UnitDef kUnits[] = {
    {"-", 1.0, "-"},
    {"", 1.0, "-"},
    {"%", 0.01, "-"},
    {"m", 1.0, "m"},
    {"mm", 1e-3, "m"},
    {"um", 1e-6, "m"},
    {"s", 1.0, "s"},
    {"ms", 1e-3, "s"},
    {"us", 1e-6, "s"},
    {"kg", 1.0, "kg"},
    {"g", 1e-3, "kg"},
    {"N", 1.0, "N"},
    {"mN", 1e-3, "N"},
    {"N m", 1.0, "N m"},
    {"N mm", 1e-3, "N m"},
    {"mN m", 1e-3, "N m"},
    {"J", 1.0, "J"},
    {"mJ", 1e-3, "J"},
    {"J/m", 1.0, "J/m"},
    {"mJ/mm", 1.0, "J/m"},
    {"mJ/g", 1.0, "J/kg"},
    {"m/s", 1.0, "m/s"},
    {"mm/s", 1e-3, "m/s"},
    {"rad/s", 1.0, "rad/s"},
    {"rpm", 0.10471975511965977, "rad/s"},
    {"rad", 1.0, "rad"},
    {"deg", 0.017453292519943295, "rad"},
    {"kg/m3", 1.0, "kg/m3"},
    {"g/mL", 1000.0, "kg/m3"},
    {"Pa", 1.0, "Pa"},
    {"kPa", 1e3, "Pa"},
};

[[noreturn]] void fail(std::string_view source, std::size_t line, const std::string& what) {
  if (line == 0) throw InputError(fmt::format("{}: {}", source, what));
  throw InputError(fmt::format("{}:{}: {}", source, line, what));
}

// "name [unit]" -> name, unit; a header without brackets is an error (units are mandatory).
void split_header(const std::string& field, std::string& name, std::string& unit,
                  std::string_view source, std::size_t line) {
  const auto open = field.find('[');
  const auto close = field.rfind(']');
  if (open == std::string::npos || close == std::string::npos || close < open)
    fail(source, line, "column '" + field + "' has no unit: write 'name [unit]' ('[-]' for none)");
  name = trim(std::string_view(field).substr(0, open));
  unit = trim(std::string_view(field).substr(open + 1, close - open - 1));
  if (name.empty()) fail(source, line, "column '" + field + "' has no name");
}

// "100 mm/s" or "100mm/s" -> value in SI and its SI unit.
double condition_value(const std::string& text, std::string& si, std::string_view source,
                       std::size_t line) {
  double v = 0.0;
  const char* b = text.data();
  const auto [end, ec] = std::from_chars(b, b + text.size(), v);
  if (ec != std::errc())
    fail(source, line, "condition '" + text + "' does not start with a number");
  const std::string unit = trim(std::string_view(end, b + text.size() - end));
  double factor = 1.0;
  if (!unit_to_si(unit, factor, si)) fail(source, line, "unknown unit '" + unit + "'");
  return v * factor;
}

} // namespace

bool unit_to_si(const std::string& unit, double& factor, std::string& si_name) {
  for (const UnitDef& u : kUnits)
    if (unit == u.name) {
      factor = u.factor;
      si_name = u.si;
      return true;
    }
  return false;
}

bool MeasuredData::has(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name) return true;
  return false;
}

std::vector<double> MeasuredData::column(const std::string& name) const {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k].name == name) {
      std::vector<double> out;
      out.reserve(rows.size());
      for (const auto& r : rows) out.push_back(r[k]);
      return out;
    }
  throw InputError(source_file + ": no column '" + name + "'");
}

std::vector<double> MeasuredData::column(const std::string& name,
                                         const std::string& si_unit) const {
  for (const auto& c : columns)
    if (c.name == name && c.si_unit != si_unit)
      throw InputError(fmt::format("{}: column '{}' is in {} ({}), expected a unit of {}",
                                   source_file, name, c.unit.empty() ? "no unit" : c.unit,
                                   c.si_unit.empty() ? "dimensionless" : c.si_unit, si_unit));
  return column(name);
}

std::vector<double> MeasuredData::uncertainty(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name && c.uncertainty >= 0) return column(columns[c.uncertainty].name);
  if (!has(name)) throw InputError(source_file + ": no column '" + name + "'");
  return {};
}

double MeasuredData::condition(const std::string& name) const {
  const auto it = conditions.find(name);
  if (it == conditions.end()) throw InputError(source_file + ": no condition '" + name + "'");
  return it->second;
}

MeasuredData parse_measured_data(std::string_view text, std::string_view source) {
  MeasuredData d;
  d.source_file = std::string(source);
  // Metadata: "# key: value" lines before the header. Other comment lines are free text.
  std::istringstream in{std::string(text)};
  std::string raw;
  std::size_t number = 0, header_line = 0;
  bool format_seen = false;
  std::map<std::string, std::size_t> meta_line;
  while (std::getline(in, raw)) {
    ++number;
    const std::string line = trim(raw);
    if (line.empty()) continue;
    if (line[0] != '#') {
      header_line = number;
      break;
    }
    const std::string body = trim(std::string_view(line).substr(1));
    if (body == kFormatLine) {
      format_seen = true;
      continue;
    }
    const auto colon = body.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = trim(std::string_view(body).substr(0, colon));
    const std::string value = trim(std::string_view(body).substr(colon + 1));
    if (key.empty() || key.find(' ') != std::string::npos) {
      if (key.rfind("condition ", 0) != 0) continue; // prose that happens to hold a colon
    }
    d.meta[key] = value;
    meta_line[key] = number;
  }
  if (!format_seen)
    fail(source, 1, fmt::format("not a measured-data file: no '# {}' line", kFormatLine));
  for (const char* required : {"experiment", "source", "replicates"})
    if (!d.meta.count(required))
      fail(source, 0, fmt::format("metadata '# {}: ...' missing", required));
  d.experiment = d.meta["experiment"];
  {
    const std::string& r = d.meta["replicates"];
    const auto [p, ec] = std::from_chars(r.data(), r.data() + r.size(), d.replicates);
    if (ec != std::errc() || p != r.data() + r.size() || d.replicates < 1)
      fail(source, meta_line["replicates"],
           "replicates must be a whole number >= 1, not '" + r + "'");
  }
  for (const auto& [key, value] : d.meta) {
    if (key.rfind("condition ", 0) != 0) continue;
    const std::string name = trim(std::string_view(key).substr(10));
    std::string si;
    d.conditions[name] = condition_value(value, si, source, meta_line[key]);
    d.condition_units[name] = si;
  }
  if (header_line == 0) fail(source, 0, "no header line with columns");

  // The header is split at commas only (a name may hold spaces: "[N m]"); the rows are read
  // by the numeric reader with every line up to the header turned into a comment, so its
  // line numbers stay those of the file.
  std::string header_text, rows_text;
  {
    std::istringstream again{std::string(text)};
    std::size_t n = 0;
    while (std::getline(again, raw)) {
      ++n;
      if (n < header_line) {
        rows_text += "#\n";
      } else if (n == header_line) {
        header_text = raw;
        rows_text += "#\n";
      } else {
        rows_text += raw + "\n";
      }
    }
  }
  std::size_t start = 0;
  while (true) {
    const auto comma = header_text.find(',', start);
    MeasuredColumn c;
    split_header(trim(std::string_view(header_text).substr(start, comma - start)), c.name, c.unit,
                 source, header_line);
    if (!unit_to_si(c.unit, c.to_si, c.si_unit))
      fail(source, header_line, "column '" + c.name + "': unknown unit '" + c.unit + "'");
    d.columns.push_back(std::move(c));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  const NumericData num = parse_numeric_text(rows_text, source, {.finite_only = true});
  // NAME_u is the uncertainty (one standard deviation unless the metadata says otherwise) of
  // NAME; it must be in a unit of the same kind.
  for (std::size_t k = 0; k < d.columns.size(); ++k) {
    const std::string& n = d.columns[k].name;
    if (n.size() < 3 || n.compare(n.size() - 2, 2, "_u") != 0) continue;
    const std::string of = n.substr(0, n.size() - 2);
    bool found = false;
    for (auto& c : d.columns)
      if (c.name == of) {
        if (c.si_unit != d.columns[k].si_unit)
          fail(source, header_line,
               "uncertainty '" + n + "' is in " + d.columns[k].unit + " but '" + of + "' is in " +
                   c.unit);
        c.uncertainty = static_cast<int>(k);
        found = true;
      }
    if (!found)
      fail(source, header_line, "uncertainty column '" + n + "' has no column '" + of + "'");
  }
  for (const auto& block : num.blocks)
    for (const auto& row : block.rows) {
      if (row.size() != d.columns.size())
        fail(source, block.first_line,
             fmt::format("{} values in a row of a block but {} columns in the header", row.size(),
                         d.columns.size()));
      std::vector<double> si(row.size());
      for (std::size_t k = 0; k < row.size(); ++k) si[k] = row[k] * d.columns[k].to_si;
      d.rows.push_back(std::move(si));
    }
  if (d.rows.empty()) fail(source, header_line, "no data rows");
  return d;
}

MeasuredData read_measured_data(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path.string() + ": cannot open measured-data file");
  std::ostringstream s;
  s << f.rdbuf();
  return parse_measured_data(s.str(), path.string());
}

} // namespace pstac::io
