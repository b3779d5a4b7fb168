#include "parallel/exchange.hpp"

#include "core/error.hpp"

#include <limits>
#include <numeric>
#include <string>

namespace pstac::parallel {

namespace {
int as_count(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw RunError("an MPI message of " + std::to_string(n) +
                   " doubles is larger than MPI counts allow: use more ranks");
  return static_cast<int>(n);
}
} // namespace

Received exchange_all(MPI_Comm comm, const std::vector<std::vector<double>>& out) {
  int nranks = 1;
  MPI_Comm_size(comm, &nranks);
  std::vector<int> send_counts(nranks), send_offsets(nranks, 0);
  std::size_t total = 0;
  for (int r = 0; r < nranks; ++r) {
    send_counts[r] = as_count(out[r].size());
    send_offsets[r] = as_count(total);
    total += out[r].size();
  }
  std::vector<double> send;
  send.reserve(total);
  for (const auto& b : out) send.insert(send.end(), b.begin(), b.end());
  Received in;
  in.counts.resize(nranks);
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, in.counts.data(), 1, MPI_INT, comm);
  in.offsets.assign(nranks, 0);
  std::size_t got = 0;
  for (int r = 0; r < nranks; ++r) {
    in.offsets[r] = as_count(got);
    got += in.counts[r];
  }
  in.data.resize(got);
  MPI_Alltoallv(send.data(), send_counts.data(), send_offsets.data(), MPI_DOUBLE, in.data.data(),
                in.counts.data(), in.offsets.data(), MPI_DOUBLE, comm);
  return in;
}

void exchange_peers(MPI_Comm comm, const std::vector<int>& peers_out,
                    const std::vector<std::vector<double>>& send, const std::vector<int>& peers_in,
                    std::vector<std::vector<double>>& recv, int tag) {
  std::vector<MPI_Request> req(peers_out.size() + peers_in.size());
  std::size_t q = 0;
  for (std::size_t k = 0; k < peers_in.size(); ++k)
    MPI_Irecv(recv[k].data(), as_count(recv[k].size()), MPI_DOUBLE, peers_in[k], tag, comm,
              &req[q++]);
  for (std::size_t k = 0; k < peers_out.size(); ++k)
    MPI_Isend(send[k].data(), as_count(send[k].size()), MPI_DOUBLE, peers_out[k], tag, comm,
              &req[q++]);
  MPI_Waitall(static_cast<int>(q), req.data(), MPI_STATUSES_IGNORE);
}

} // namespace pstac::parallel
