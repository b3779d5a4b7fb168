// The rank of this process among the ranks of its node (to pick one GPU per rank).
#pragma once

#include <mpi.h>

namespace pstac::parallel {

// Rank within MPI_COMM_TYPE_SHARED of `comm` (collective over comm).
int node_local_rank(MPI_Comm comm);

} // namespace pstac::parallel
