// PETSc's initialisation for the CFD solvers: once per process, finalised before MPI.
#pragma once

#include <string>
#include <vector>

namespace pstac::cfd {

// Starts PETSc on MPI_COMM_WORLD (MPI already running) the first time it is called, remembering
// the PETSc options on pstac's command line (core/cli.hpp: petsc_option_tokens) for the
// solvers; later calls do nothing. Safe to call from every rank, collectively.
void ensure_petsc(const std::vector<std::string>& command_line);

// The command line's PETSc options that ensure_petsc found ("" before it ran).
const std::string& petsc_cli_options();

// Ends PETSc if it was started; main() calls it before MPI_Finalize.
void finalize_petsc();

} // namespace pstac::cfd
