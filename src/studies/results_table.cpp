#include "studies/results_table.hpp"

#include "core/error.hpp"
#include "studies/binding.hpp"

#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>

namespace pstac::studies {

namespace {

// One CSV line's fields; double quotes protect commas ("" is a quote).
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

// "repose_angle [rad]" -> name "repose_angle", unit "rad".
void split_header(const std::string& h, std::string& name, std::string& unit) {
  const auto b = h.find(" [");
  name = trim_text(h.substr(0, b));
  unit = b == std::string::npos ? "" : h.substr(b + 2, h.size() - b - 3);
}

} // namespace

TableColumns read_results_columns(const std::string& path,
                                  const std::vector<std::string>& columns) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the results table");
  std::string line;
  long lineno = 0;
  std::vector<std::string> head;
  while (std::getline(in, line)) {
    ++lineno;
    if (!trim_text(line).empty() && line[0] != '#') {
      head = fields(line);
      break;
    }
  }
  if (head.empty()) throw InputError(path + ": empty results table (no header)");
  std::vector<std::string> names(head.size()), units(head.size());
  for (std::size_t c = 0; c < head.size(); ++c) split_header(head[c], names[c], units[c]);
  TableColumns t;
  std::vector<std::size_t> index;
  for (const std::string& want : columns) {
    std::size_t found = head.size();
    for (std::size_t c = 0; c < head.size(); ++c)
      if (names[c] == want) found = c;
    if (found == head.size()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw InputError(
          fmt::format("{}:{}: no column '{}' (columns: {})", path, lineno, want, known));
    }
    index.push_back(found);
    t.names.push_back(want);
    t.units.push_back(units[found]);
  }
  std::size_t status = head.size();
  for (std::size_t c = 0; c < head.size(); ++c)
    if (names[c] == "status") status = c;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++lineno;
    if (trim_text(line).empty() || line[0] == '#') continue;
    const std::vector<std::string> f = fields(line);
    if (f.size() != head.size())
      throw InputError(fmt::format("{}:{}: {} fields where the header has {}", path, lineno,
                                   f.size(), head.size()));
    if (status < head.size() && trim_text(f[status]) != "ok") continue; // failed or missing
    std::vector<double> row;
    for (std::size_t k = 0; k < index.size(); ++k) {
      const std::string v = trim_text(f[index[k]]);
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(x))
        throw InputError(fmt::format("{}:{}: column '{}' is {} in a finished row (the run gave "
                                     "no such output?)",
                                     path, lineno, columns[k],
                                     v.empty() ? std::string("empty") : "'" + v + "'"));
      row.push_back(x);
    }
    rows.push_back(std::move(row));
    t.lines.push_back(lineno);
  }
  if (rows.empty()) throw InputError(path + ": no finished rows (status ok) to read");
  t.values.resize(static_cast<Eigen::Index>(rows.size()),
                  static_cast<Eigen::Index>(columns.size()));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t k = 0; k < columns.size(); ++k)
      t.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = rows[i][k];
  return t;
}

void append_rows(TableColumns& to, const TableColumns& more, const std::string& path) {
  for (std::size_t c = 0; c < to.names.size(); ++c)
    if (more.units[c] != to.units[c])
      throw InputError(fmt::format("{}: column '{}' is in [{}], the first table's in [{}]", path,
                                   to.names[c], more.units[c], to.units[c]));
  Eigen::MatrixXd v(to.values.rows() + more.values.rows(), to.values.cols());
  v << to.values, more.values;
  to.values = v;
  to.lines.insert(to.lines.end(), more.lines.begin(), more.lines.end());
}

} // namespace pstac::studies
