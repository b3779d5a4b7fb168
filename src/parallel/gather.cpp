#include "parallel/gather.hpp"

#include <numeric>

namespace pstac::parallel {

std::vector<double> gather_doubles(const std::vector<double>& mine, MPI_Comm comm, int root) {
  int rank = 0, nranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &nranks);
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(nranks), displs(nranks, 0);
  if (root < 0)
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  else
    MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm);
  std::partial_sum(counts.begin(), counts.end() - 1, displs.begin() + 1);
  const bool receives = root < 0 || rank == root;
  std::vector<double> all(receives ? displs.back() + counts.back() : 0);
  if (root < 0)
    MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                   MPI_DOUBLE, comm);
  else
    MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                MPI_DOUBLE, root, comm);
  return all;
}

} // namespace pstac::parallel
