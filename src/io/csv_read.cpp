#include "io/csv_read.hpp"

#include "core/error.hpp"

#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace pstac::io {

namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  if (line.find(',') != std::string_view::npos) {
    std::size_t start = 0;
    while (true) {
      const auto comma = line.find(',', start);
      fields.push_back(trim(line.substr(start, comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return fields;
  }
  std::size_t pos = 0;
  while ((pos = line.find_first_not_of(" \t\r", pos)) != std::string_view::npos) {
    const auto end = line.find_first_of(" \t\r", pos);
    fields.push_back(line.substr(pos, end - pos));
    pos = end;
  }
  return fields;
}

class Parser {
public:
  Parser(std::string_view source, CsvReadOptions options) : source_(source), options_(options) {}

  void line(std::string_view raw, std::size_t number) {
    const auto hash = raw.find('#');
    const bool comment = hash != std::string_view::npos;
    const std::string_view text = trim(raw.substr(0, hash));
    if (text.empty()) {
      if (!comment) open_ = false; // a truly blank line ends the block
      return;
    }
    const auto fields = split_fields(text);
    if (options_.header && !header_done_) {
      for (auto f : fields) data_.header.emplace_back(f);
      header_done_ = true;
      return;
    }
    std::vector<double> row;
    row.reserve(fields.size());
    for (auto f : fields) row.push_back(number_at(f, number));
    if (!open_) {
      data_.blocks.push_back({number, {}});
      open_ = true;
    }
    NumericBlock& block = data_.blocks.back();
    const std::size_t expected =
        !block.rows.empty() ? block.rows.front().size() : data_.header.size();
    if (expected != 0 && row.size() != expected) {
      fail(number, fmt::format("expected {} values, found {}", expected, row.size()));
    }
    block.rows.push_back(std::move(row));
  }

  NumericData finish() { return std::move(data_); }

private:
  double number_at(std::string_view field, std::size_t number) const {
    if (field.empty()) fail(number, "empty field");
    // from_chars rejects a leading '+', which hand-written data files do use.
    std::string_view digits = field.front() == '+' ? field.substr(1) : field;
    double value = 0.0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
      fail(number, fmt::format("'{}' is not a number", field));
    }
    if (options_.finite_only && !std::isfinite(value))
      fail(number, fmt::format("'{}' is not a finite number", field));
    return value;
  }

  [[noreturn]] void fail(std::size_t number, const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", source_, number, what));
  }

  std::string_view source_;
  CsvReadOptions options_;
  NumericData data_;
  bool header_done_ = false;
  bool open_ = false;
};

} // namespace

NumericData parse_numeric_text(std::string_view text, std::string_view source,
                               CsvReadOptions options) {
  Parser parser(source, options);
  std::size_t number = 0, start = 0;
  while (start < text.size()) {
    const auto end = text.find('\n', start);
    parser.line(text.substr(start, end - start), ++number);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parser.finish();
}

NumericData read_numeric_file(const std::filesystem::path& path, CsvReadOptions options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_numeric_text(text.str(), path.string(), options);
}

} // namespace pstac::io
