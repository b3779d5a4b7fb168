#include "cfd/petsc_session.hpp"

#include "core/cli.hpp"
#include "core/error.hpp"

#include <petscsys.h>

namespace pstac::cfd {

namespace {
bool started = false;
std::string cli_options;
} // namespace

void ensure_petsc(const std::vector<std::string>& command_line) {
  if (started) return;
  PETSC_COMM_WORLD = MPI_COMM_WORLD;
  if (PetscInitializeNoArguments() != 0) throw RunError("PETSc did not initialise");
  started = true;
  petsc_option_tokens(command_line, &cli_options);
}

const std::string& petsc_cli_options() {
  return cli_options;
}

void finalize_petsc() {
  if (!started) return;
  PetscFinalize();
  started = false;
}

} // namespace pstac::cfd
