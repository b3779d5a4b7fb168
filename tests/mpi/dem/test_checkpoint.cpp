// Checkpoint and restart: a run on one rank is checkpointed, continued on all ranks of
// MPI_COMM_WORLD (a different rank count), and must match the same run left uninterrupted.
#include "dem_case.hpp"
#include "ensure_mpi.hpp"
#include "io/checkpoint.hpp"
#include "pstac_catch.hpp"
#include "scratch_dir.hpp"

#include <cstdio>

using namespace pstac;
using namespace pstac::dem;
using namespace pstac::dem::testcase;

TEST_CASE("a checkpoint continues on another rank count", "[mpi][dem][checkpoint]") {
  const int before = 800, after = 1200;
  // One folder per rank count (ctest runs np=1, 2, 4 at once), emptied by rank 0.
  const std::string folder = "checkpoint_np" + std::to_string(world_size());
  const auto dir = world_rank() == 0 ? scratch_dir("mpi_dem", folder)
                                     : std::filesystem::path(PSTAC_BINARY_DIR) / "test_output" /
                                           "mpi_dem" / folder;
  MPI_Barrier(MPI_COMM_WORLD);
  for (Case c : {Case::Slider, Case::History}) {
    INFO(name(c) << ", restarted on " << world_size() << " ranks");
    // Every rank runs the serial reference; rank 0's serial run writes the checkpoint.
    auto ref = build(MPI_COMM_SELF, c);
    for (int k = 0; k < before; ++k) ref->step();
    const auto path = dir / ("case" + std::to_string(static_cast<int>(c)) + ".h5");
    MPI_Comm writer;
    MPI_Comm_split(MPI_COMM_WORLD, world_rank() == 0 ? 0 : MPI_UNDEFINED, 0, &writer);
    if (world_rank() == 0) {
      // The reference itself writes (on a one-rank communicator of its own).
      auto w = build(writer, c);
      for (int k = 0; k < before; ++k) w->step();
      io::write_checkpoint(*w, path);
      MPI_Comm_free(&writer);
    }
    MPI_Barrier(MPI_COMM_WORLD);

    // Restart on every rank of WORLD from a fresh build of the same case.
    auto par = build(MPI_COMM_WORLD, c);
    io::read_checkpoint(*par, path);
    CHECK(par->time == ref->time);
    CHECK(par->steps == ref->steps);
    CHECK(par->particle_count() == ref->particle_count());
    for (int k = 0; k < after; ++k) {
      ref->step();
      par->step();
    }
    CHECK(ref->inserting() == false); // the pour ended after the restart: inserter state kept
    CHECK(par->particle_count() == ref->particle_count());
    CHECK(par->lost() == ref->lost());
    const Comparison cmp = compare(*par, *ref);
    CHECK(summed(*par, cmp.missing) == 0);
    const long differ = summed(*par, cmp.differ);
    if (world_rank() == 0)
      std::printf("checkpoint, %s: restarted on %d ranks after %d steps, %d more: max |dx|/L = "
                  "%.3g, %ld particles differ in bits\n",
                  name(c), world_size(), before, after, cmp.max_dx, differ);
    // Bit-for-bit here; a restart adds a rebuild, and a periodic wrap done at another step
    // rounds differently ((x + dx) - L vs (x - L) + dx), so round-off is what is promised.
    CHECK(cmp.max_dx <= 1e-9);
    CHECK(cmp.max_dv <= 1e-9);
  }
}
