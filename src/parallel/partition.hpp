// Partitioning of the block graph over ranks: METIS k-way when built with METIS, else
// weighted recursive coordinate bisection.
#pragma once

#include "parallel/block_grid.hpp"

#include <string>
#include <vector>

namespace pstac::parallel {

// Owner rank of every block, balancing the sum of `work` (one value per block, > 0) and
// keeping the cut between ranks small. Deterministic: the same input gives the same owners.
std::vector<int> partition_blocks(const BlockGrid& grid, const std::vector<double>& work,
                                  int nparts);

// Max over mean of the work per rank under `owner` (1 is perfect balance).
double imbalance(const std::vector<int>& owner, const std::vector<double>& work, int nparts);

// "metis" or "bisection": what partition_blocks() uses in this build.
std::string partition_method();

// Recursive coordinate bisection (also the METIS-less fallback; exposed for tests).
std::vector<int> bisect_blocks(const BlockGrid& grid, const std::vector<double>& work, int nparts);

} // namespace pstac::parallel
