// Gathering every rank's doubles, in rank order, onto one rank or all of them.
#pragma once

#include <mpi.h>
#include <vector>

namespace pstac::parallel {

// Collective: the concatenation of every rank's `mine`, rank 0's first. On `root` (every rank
// when root < 0); empty elsewhere.
std::vector<double> gather_doubles(const std::vector<double>& mine, MPI_Comm comm, int root = 0);

} // namespace pstac::parallel
