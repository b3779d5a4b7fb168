// Entry point for Catch2 tests that run under mpirun: MPI is initialised around the session.
#include <mpi.h>
#if PSTAC_CATCH2_MAJOR >= 3
#include <catch2/catch_session.hpp>
#else
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#endif
#ifdef PSTAC_TEST_PETSC
#include "cfd/petsc_session.hpp"
#endif

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  Catch::Session session;
  // Only rank 0 reports; every rank runs every test so collectives match.
  const int rc = session.run(argc, argv);
  int worst = 0;
  MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
#ifdef PSTAC_TEST_PETSC
  pstac::cfd::finalize_petsc(); // PETSc, started by the CFD tests, ends before MPI
#endif
  MPI_Finalize();
  return worst;
}
