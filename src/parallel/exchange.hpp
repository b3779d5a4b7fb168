// Moving buffers of doubles between ranks: all-to-all at re-bin time (migration, ghost set-up)
// and point-to-point among fixed peers every step (ghost updates).
#pragma once

#include <mpi.h>
#include <vector>

namespace pstac::parallel {

struct Received {
  std::vector<double> data; // what every rank sent here, in rank order
  std::vector<int> counts;  // doubles from each rank
  std::vector<int> offsets; // where each rank's part starts in data
};

// Sends out[r] to rank r (out has one buffer per rank, the own one included). Collective.
Received exchange_all(MPI_Comm comm, const std::vector<std::vector<double>>& out);

// Sends send[k] to peers_out[k] and receives recv[k] (sized by the caller) from peers_in[k].
// Non-blocking sends and receives, completed before returning.
void exchange_peers(MPI_Comm comm, const std::vector<int>& peers_out,
                    const std::vector<std::vector<double>>& send, const std::vector<int>& peers_in,
                    std::vector<std::vector<double>>& recv, int tag);

} // namespace pstac::parallel
