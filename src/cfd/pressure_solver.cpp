#include "cfd/pressure_solver.hpp"

#include "cfd/petsc_session.hpp"
#include "core/error.hpp"

#include <petscksp.h>

namespace pstac::cfd {

namespace {

void check(PetscErrorCode code, const char* what) {
  if (code != 0)
    throw RunError(std::string("PETSc: ") + what + " failed (error " +
                   std::to_string(static_cast<int>(code)) + ")");
}

} // namespace

struct PressureSolver::Impl {
  Mat A = nullptr;
  Vec x = nullptr, b = nullptr;
  KSP ksp = nullptr;
  MatNullSpace nullspace = nullptr;
  PetscInt first = 0, rows = 0;
};

PressureSolver::PressureSolver(MPI_Comm comm, std::int64_t local_rows, std::int64_t first_row,
                               const std::vector<MatrixEntry>& entries, bool singular, double rtol,
                               const std::string& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.first = static_cast<PetscInt>(first_row);
  m.rows = static_cast<PetscInt>(local_rows);
  // Rows hold at most 7 entries (one per neighbour and the diagonal).
  check(MatCreateAIJ(comm, m.rows, m.rows, PETSC_DETERMINE, PETSC_DETERMINE, 7, nullptr, 6, nullptr,
                     &m.A),
        "MatCreateAIJ");
  check(MatSetOption(m.A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE), "MatSetOption");
  for (const MatrixEntry& e : entries) {
    const PetscInt r = static_cast<PetscInt>(e.row), c = static_cast<PetscInt>(e.col);
    const PetscScalar v = e.value;
    check(MatSetValues(m.A, 1, &r, 1, &c, &v, ADD_VALUES), "MatSetValues");
  }
  check(MatAssemblyBegin(m.A, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(m.A, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  check(MatSetOption(m.A, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption symmetric");
  check(MatSetOption(m.A, MAT_SPD, singular ? PETSC_FALSE : PETSC_TRUE), "MatSetOption spd");
  if (singular) {
    check(MatNullSpaceCreate(comm, PETSC_TRUE, 0, nullptr, &m.nullspace), "MatNullSpaceCreate");
    check(MatSetNullSpace(m.A, m.nullspace), "MatSetNullSpace");
    check(MatSetTransposeNullSpace(m.A, m.nullspace), "MatSetTransposeNullSpace");
  }
  check(MatCreateVecs(m.A, &m.x, &m.b), "MatCreateVecs");
  check(KSPCreate(comm, &m.ksp), "KSPCreate");
  check(KSPSetOperators(m.ksp, m.A, m.A), "KSPSetOperators");
  check(KSPSetType(m.ksp, KSPCG), "KSPSetType");
  PC pc = nullptr;
  check(KSPGetPC(m.ksp, &pc), "KSPGetPC");
  // BoomerAMG where PETSc has hypre: on the graded cylinder grid it takes 6 CG iterations a step
  // where GAMG's defaults take 34 (half the wall time of the whole step); GAMG otherwise.
#ifdef PETSC_HAVE_HYPRE
  check(PCSetType(pc, PCHYPRE), "PCSetType");
  check(PCHYPRESetType(pc, "boomeramg"), "PCHYPRESetType");
#else
  check(PCSetType(pc, PCGAMG), "PCSetType");
#endif
  check(KSPSetTolerances(m.ksp, rtol, 1e-50, PETSC_DEFAULT, 10000), "KSPSetTolerances");
  check(KSPSetInitialGuessNonzero(m.ksp, PETSC_TRUE), "KSPSetInitialGuessNonzero");
  if (!options.empty() && PetscOptionsInsertString(nullptr, options.c_str()) != 0)
    throw InputError("[cfd] petsc_options are not valid PETSc options: " + options);
  const std::string& cli = petsc_cli_options();
  if (!cli.empty() && PetscOptionsInsertString(nullptr, cli.c_str()) != 0)
    throw InputError("the PETSc options on the command line are not valid: " + cli);
  if (KSPSetFromOptions(m.ksp) != 0)
    throw CollectiveInputError(
        "PETSc rejected the pressure solver's options ([cfd] petsc_options '" + options +
        "', command line '" + cli + "'; PETSc's message is above)");
  check(KSPSetReusePreconditioner(m.ksp, PETSC_TRUE), "KSPSetReusePreconditioner");
  check(KSPSetUp(m.ksp), "KSPSetUp");
}

PressureSolver::~PressureSolver() {
  Impl& m = *impl_;
  KSPDestroy(&m.ksp);
  VecDestroy(&m.x);
  VecDestroy(&m.b);
  if (m.nullspace) MatNullSpaceDestroy(&m.nullspace);
  MatDestroy(&m.A);
}

SolveStats PressureSolver::solve(const std::vector<double>& b, std::vector<double>& x) {
  Impl& m = *impl_;
  if (static_cast<PetscInt>(b.size()) != m.rows || static_cast<PetscInt>(x.size()) != m.rows)
    throw RunError("pressure solve: vector sizes differ from the owned cells");
  PetscScalar* p = nullptr;
  check(VecGetArray(m.b, &p), "VecGetArray");
  std::copy(b.begin(), b.end(), p);
  check(VecRestoreArray(m.b, &p), "VecRestoreArray");
  check(VecGetArray(m.x, &p), "VecGetArray");
  std::copy(x.begin(), x.end(), p);
  check(VecRestoreArray(m.x, &p), "VecRestoreArray");
  if (m.nullspace) check(MatNullSpaceRemove(m.nullspace, m.b), "MatNullSpaceRemove");
  check(KSPSolve(m.ksp, m.b, m.x), "KSPSolve");
  // A right-hand side at round-off (the old pressure already balances the forces: a fluid at
  // rest under gravity) makes any nonzero guess "diverge" against it: solve again from zero.
  KSPConvergedReason first;
  check(KSPGetConvergedReason(m.ksp, &first), "KSPGetConvergedReason");
  if (first == KSP_DIVERGED_DTOL) {
    check(VecSet(m.x, 0.0), "VecSet");
    check(KSPSolve(m.ksp, m.b, m.x), "KSPSolve");
  }
  if (m.nullspace) check(MatNullSpaceRemove(m.nullspace, m.x), "MatNullSpaceRemove");
  const PetscScalar* q = nullptr;
  check(VecGetArrayRead(m.x, &q), "VecGetArrayRead");
  std::copy(q, q + m.rows, x.begin());
  check(VecRestoreArrayRead(m.x, &q), "VecRestoreArrayRead");
  SolveStats s;
  PetscInt its = 0;
  KSPConvergedReason reason;
  check(KSPGetIterationNumber(m.ksp, &its), "KSPGetIterationNumber");
  check(KSPGetResidualNorm(m.ksp, &s.residual), "KSPGetResidualNorm");
  check(KSPGetConvergedReason(m.ksp, &reason), "KSPGetConvergedReason");
  s.iterations = static_cast<int>(its);
  s.converged = reason > 0;
  s.reason = KSPConvergedReasons[reason];
  return s;
}

std::string PressureSolver::method() const {
  KSPType kt = nullptr;
  PCType pt = nullptr;
  PC pc = nullptr;
  KSPGetType(impl_->ksp, &kt);
  KSPGetPC(impl_->ksp, &pc);
  PCGetType(pc, &pt);
  return std::string(kt ? kt : "?") + " + " + (pt ? pt : "?");
}

} // namespace pstac::cfd
