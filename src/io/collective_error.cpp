#include "io/collective_error.hpp"

#include "core/error.hpp"

namespace pstac::io {

namespace {

// Broadcasts `message` from `root`; returns the broadcast text on every rank.
std::string broadcast_text(std::string message, int root, MPI_Comm comm) {
  unsigned long long n = message.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, root, comm);
  message.resize(n);
  if (n > 0) MPI_Bcast(message.data(), static_cast<int>(n), MPI_CHAR, root, comm);
  return message;
}

} // namespace

void throw_if_root_failed(const std::string& root_error, MPI_Comm comm) {
  const std::string message = broadcast_text(root_error, 0, comm);
  if (!message.empty()) throw RunError(message);
}

// The lowest failing rank's message on every rank ("" when none failed).
std::string first_error(const std::string& local_error, MPI_Comm comm) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const int mine = local_error.empty() ? size : rank;
  int first = size;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == size) return {};
  return broadcast_text(rank == first ? local_error : std::string(), first, comm);
}

void throw_if_any_failed(const std::string& local_error, MPI_Comm comm) {
  if (std::string e = first_error(local_error, comm); !e.empty()) throw RunError(e);
}

void throw_input_if_any_failed(const std::string& local_error, MPI_Comm comm) {
  if (std::string e = first_error(local_error, comm); !e.empty()) throw CollectiveInputError(e);
}

} // namespace pstac::io
