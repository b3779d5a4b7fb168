#include "studies/binding.hpp"

#include "core/error.hpp"
#include "core/units.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>

namespace pstac::studies {

std::string trim_text(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split_list(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) {
    item = trim_text(item);
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> parse_pairs(const std::string& text,
                                                             const std::string& where) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& item : split_list(text)) {
    const auto colon = item.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == item.size())
      throw InputError(where + ": '" + item + "' is not 'column:target'");
    out.emplace_back(trim_text(item.substr(0, colon)), trim_text(item.substr(colon + 1)));
  }
  return out;
}

const config::KeySpec* find_key_spec(const config::Schema& schema, const std::string& dotted) {
  const auto dot = dotted.rfind('.');
  if (dot == std::string::npos || dot == 0) return nullptr;
  const config::SectionSpec* sec = schema.match(dotted.substr(0, dot));
  return sec ? sec->find_key(dotted.substr(dot + 1)) : nullptr;
}

const config::KeySpec& require_key(const std::string& scenario, const std::string& dotted,
                                   const std::string& where) {
  const scenarios::ScenarioInfo* info = scenarios::find(scenario);
  const config::KeySpec* k = info ? find_key_spec(info->schema(), dotted) : nullptr;
  if (!k)
    throw InputError(where + ": '" + dotted + "' is not a key of scenario '" + scenario +
                     "' (see pstac --help-config " + scenario + ")");
  return *k;
}

namespace {

int column_index(const io::MeasuredData& d, const std::string& name) {
  for (std::size_t i = 0; i < d.columns.size(); ++i)
    if (d.columns[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string column_names(const io::MeasuredData& d) {
  std::string s;
  for (const auto& c : d.columns) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

// The measured column's SI unit must be the dimension's SI unit.
void check_unit(const io::MeasuredColumn& col, config::Dim dim, const std::string& what,
                const std::string& where) {
  const std::string want = units::si_name(dim);
  if (col.si_unit != want)
    throw InputError(fmt::format("{}: column '{}' is in [{}] ({}), but {} is {} ({})", where,
                                 col.name, col.unit, col.si_unit, what, units::dim_name(dim),
                                 want));
}

} // namespace

std::vector<const ConditionBinding*>
distinct_conditions(const std::vector<ConditionBinding>& conditions) {
  std::vector<const ConditionBinding*> out;
  for (const auto& c : conditions)
    if (std::none_of(out.begin(), out.end(), [&](auto* o) { return o->index == c.index; }))
      out.push_back(&c);
  return out;
}

std::string condition_override(const ConditionBinding& c, double column_value) {
  return fmt::format("{}={:.17g}", c.key, c.factor * column_value);
}

std::vector<std::string> BoundData::row_overrides(std::size_t row) const {
  std::vector<std::string> ov;
  for (const auto& c : conditions) ov.push_back(condition_override(c, data.rows[row][c.index]));
  return ov;
}

namespace {

// "section.key*2.5" -> key and factor (1 without '*'); the factor must be a positive number.
std::pair<std::string, double> split_factor(const std::string& target, const std::string& where) {
  const auto star = target.find('*');
  if (star == std::string::npos) return {target, 1.0};
  const std::string key = trim_text(target.substr(0, star));
  const std::string f = trim_text(target.substr(star + 1));
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(f, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != f.size() || f.empty() || !(v > 0.0) || !std::isfinite(v))
    throw InputError(where + ": '" + target + "': the factor after '*' must be a positive number");
  return {key, v};
}

} // namespace

std::vector<ConditionBinding> bind_conditions(const io::MeasuredData& data,
                                              const std::string& conditions,
                                              const std::string& scenario,
                                              const std::string& where) {
  std::vector<ConditionBinding> out;
  for (const auto& [col, target] : parse_pairs(conditions, where + " conditions")) {
    const auto [key, factor] = split_factor(target, where + " conditions");
    ConditionBinding c{col, column_index(data, col), key, factor};
    if (c.index < 0)
      throw InputError(fmt::format("{} conditions: the measured file {} has no column '{}' "
                                   "(columns: {})",
                                   where, data.source_file, col, column_names(data)));
    const config::KeySpec& k = require_key(scenario, key, where + " conditions");
    if (k.type != config::Type::Real)
      throw InputError(where + " conditions: key '" + key + "' is not a real number");
    check_unit(data.columns[c.index], k.dim, "key '" + key + "'", where + " conditions");
    for (const auto& o : out)
      if (o.key == key)
        throw InputError(where + " conditions: key '" + key + "' is set by two conditions");
    out.push_back(c);
  }
  return out;
}

BoundData bind_data(const std::string& name, const std::string& measured_file,
                    const std::string& config_path, const std::string& conditions,
                    const std::string& compare, int replicates, const std::string& replicate_key,
                    const std::string& where, MPI_Comm comm) {
  BoundData b;
  b.name = name;
  b.config_path = config_path;
  b.data = io::read_measured_data(measured_file);
  b.base = config::load(config_path, {}, &scenarios::schema_of, comm);
  b.scenario = b.base.scenario();
  b.info = scenarios::find(b.scenario);
  if (!b.info || !b.info->measure)
    throw InputError(fmt::format("{}: config {} is scenario '{}', which has no outputs to "
                                 "compare with (scenarios with outputs: pile, rheometer, impact)",
                                 where, config_path, b.scenario));
  b.replicates = replicates;
  b.replicate_key = replicate_key;
  if (replicates > 1 && replicate_key.empty())
    throw InputError(where + ": replicates > 1 needs replicate_key (an integer key such as "
                             "simulation.seed that differs between replicates)");
  if (!replicate_key.empty()) {
    const config::KeySpec& k = require_key(b.scenario, replicate_key, where + " replicate_key");
    if (k.type != config::Type::Integer)
      throw InputError(where + ": replicate_key '" + replicate_key + "' is not an integer key");
  }
  b.conditions = bind_conditions(b.data, conditions, b.scenario, where);
  const auto pairs = parse_pairs(compare, where + " compare");
  if (pairs.empty()) throw InputError(where + ": compare names no measured column");
  for (const auto& [col, out] : pairs) {
    CompareBinding c{col, column_index(b.data, col), -1, out};
    if (c.index < 0)
      throw InputError(fmt::format("{} compare: the measured file {} has no column '{}' "
                                   "(columns: {})",
                                   where, measured_file, col, column_names(b.data)));
    const scenarios::OutputSpec* o = b.info->output(out);
    if (!o) {
      std::string known;
      for (const auto& s : b.info->outputs) known += (known.empty() ? "" : ", ") + s.name;
      throw InputError(fmt::format("{} compare: scenario '{}' has no output '{}' (outputs: {})",
                                   where, b.scenario, out, known));
    }
    check_unit(b.data.columns[c.index], o->dim, "output '" + out + "'", where + " compare");
    c.sigma_index = b.data.columns[c.index].uncertainty;
    if (c.sigma_index < 0)
      throw InputError(fmt::format("{} compare: column '{}' of {} has no uncertainty column "
                                   "'{}_u': the diagnosis weighs each point by its scatter",
                                   where, col, measured_file, col));
    for (std::size_t r = 0; r < b.data.rows.size(); ++r)
      if (!(b.data.rows[r][c.sigma_index] > 0.0))
        throw InputError(fmt::format("{}: row {} of {} has uncertainty {} <= 0 in '{}_u'", where,
                                     r + 1, measured_file, b.data.rows[r][c.sigma_index], col));
    b.compare.push_back(c);
  }
  if (b.rows() == 0) throw InputError(where + ": " + measured_file + " has no rows");
  return b;
}

} // namespace pstac::studies
