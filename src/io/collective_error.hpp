// Turns an error seen on some ranks into the same RunError on every rank, so no rank hangs.
#pragma once

#include "core/error.hpp"

#include <mpi.h>
#include <string>

namespace pstac::io {

// Collective: `root_error` is rank 0's message ("" when fine; ignored on other ranks). Every
// rank throws RunError with rank 0's message, or every rank returns.
void throw_if_root_failed(const std::string& root_error, MPI_Comm comm);

// Collective: each rank's message ("" when fine). When any rank failed, every rank throws
// RunError with the message of the lowest failing rank.
void throw_if_any_failed(const std::string& local_error, MPI_Comm comm);

// The same for input errors: every rank throws CollectiveInputError (printed once by rank 0,
// a quiet exit with code 2 everywhere) with the lowest failing rank's message.
void throw_input_if_any_failed(const std::string& local_error, MPI_Comm comm);

// Runs `build` (a set-up that depends only on the config and the files it names) on this rank;
// an InputError it throws here or on any other rank becomes the same CollectiveInputError on
// every rank (printed once), so a bad input never leaves a rank waiting.
template <class Build> void agree_on_input(MPI_Comm comm, Build&& build) {
  std::string error;
  try {
    build();
  } catch (const CollectiveInputError&) {
    throw;
  } catch (const InputError& e) {
    error = e.what();
  }
  throw_input_if_any_failed(error, comm);
}

} // namespace pstac::io
