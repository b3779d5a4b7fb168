// PressureSolver: PETSc KSP on the pressure matrix in the fluid layout's row ownership.
#pragma once

#include "cfd/pressure_poisson.hpp"

#include <memory>
#include <string>

namespace pstac::cfd {

struct SolveStats {
  int iterations = 0;
  double residual = 0.0; // final residual norm, as PETSc reports it
  bool converged = false;
  std::string reason;
};

// Assembles the matrix once (AIJ, this rank's owned cells as its rows), with the constant null
// space when `singular` (no side fixes the pressure); CG with hypre's BoomerAMG by default
// (GAMG where PETSc lacks hypre), both
// overridable from the options database: `options` (a [cfd] petsc_options string) is inserted
// before KSPSetFromOptions, then the command line's PETSc options again, so that the command
// line wins, as PETSc users expect. The preconditioner is built once and reused, since the matrix
// does not change.
class PressureSolver {
public:
  PressureSolver(MPI_Comm comm, std::int64_t local_rows, std::int64_t first_row,
                 const std::vector<MatrixEntry>& entries, bool singular, double rtol,
                 const std::string& options);
  ~PressureSolver();
  PressureSolver(const PressureSolver&) = delete;
  PressureSolver& operator=(const PressureSolver&) = delete;

  // Solves K x = b (b projected onto the range when singular); x is the initial guess in (a
  // guess that fails with DIVERGED_DTOL is dropped and the solve repeated from zero).
  SolveStats solve(const std::vector<double>& b, std::vector<double>& x);
  // "cg + gamg": what the options database chose.
  std::string method() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace pstac::cfd
