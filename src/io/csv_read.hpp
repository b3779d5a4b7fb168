// Reader for numeric data files (CSV or whitespace columns, # comments, blank-line blocks).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace pstac::io {

struct NumericBlock {
  std::size_t first_line = 0;            // 1-based line of the block's first row
  std::vector<std::vector<double>> rows; // every row of a block has the same length
};

struct NumericData {
  std::vector<std::string> header; // column names, when read with header = true
  std::vector<NumericBlock> blocks;
};

struct CsvReadOptions {
  bool header = false; // the first non-comment line names the columns (as in timeseries.csv)
  // Input tables (measured data, motions) must hold numbers: nan and inf are errors. pstac's
  // own outputs (timeseries.csv) write them for undefined values, so reading those allows them.
  bool finite_only = false;
};

// Values are separated by commas or, in a line without commas, by whitespace. `#` starts a
// comment; one or more blank lines end a block (gnuplot style); comment-only lines do not.
// Throws InputError "file:line: ..." for a bad number, an empty field or a ragged row.
NumericData read_numeric_file(const std::filesystem::path& path, CsvReadOptions options = {});
// The same for text already in memory; `source` names it in errors.
NumericData parse_numeric_text(std::string_view text, std::string_view source,
                               CsvReadOptions options = {});

} // namespace pstac::io
