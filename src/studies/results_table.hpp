// Reader for a study's results table (a farm's results.csv): named columns with units in the
// header ("repose_angle [rad]"), numbers, and a status column whose "ok" rows are the ones kept.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace pstac::studies {

struct TableColumns {
  std::vector<std::string> names, units; // as asked, and the unit each header gave ("" none)
  Eigen::MatrixXd values;                // rows kept (status ok, or every row without status)
  std::vector<long> lines;               // the file line of each kept row
};

// Reads `columns` (names without units) from `path`. Throws InputError "path:line: ..." for an
// unknown column (listing the known ones), a kept row whose field is empty or not a number (an
// output the run did not give), or a table without kept rows.
TableColumns read_results_columns(const std::string& path, const std::vector<std::string>& columns);

// Appends the rows of `more` (the same columns, read from `path`) to `to`; throws InputError
// naming `path` where a column's unit differs.
void append_rows(TableColumns& to, const TableColumns& more, const std::string& path);

} // namespace pstac::studies
