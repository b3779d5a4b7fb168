#include "pstac_catch.hpp"
#include "scenarios/work_ahead.hpp"

using namespace pstac;
using namespace pstac::scenarios;

namespace {
dem::Inserter pour(long count, double rate, double start) {
  dem::InsertSpec s;
  s.mode = dem::InsertSpec::Mode::Pour;
  s.count = count;
  s.rate = rate;
  s.start = start;
  return dem::Inserter(s);
}
} // namespace

TEST_CASE("work ahead counts the particles a pour will still add", "[scenarios][progress]") {
  const double dt = 1e-3;
  // No inserters: the particles now times the steps left.
  CHECK(particle_steps_ahead({}, 100.0, 1.0, 3.0, dt) == Approx(100.0 * 2000.0));
  CHECK(particle_steps_ahead({}, 100.0, 3.0, 3.0, dt) == 0.0);
  // A pour of 1000 at 1000/s from t = 0, nothing inserted yet (the inserter's own counter),
  // seen at t = 0 with 4 s to go: it grows linearly for 1 s (500 particle-seconds), then
  // holds 1000 particles for 3 s (3000 particle-seconds).
  const std::vector<dem::Inserter> ins = {pour(1000, 1000.0, 0.0)};
  CHECK(particle_steps_ahead(ins, 0.0, 0.0, 4.0, dt) == Approx(3500.0 / dt));
  // The run ends mid-pour at 0.5 s: 500 particles at the end, 125 particle-seconds.
  CHECK(particle_steps_ahead(ins, 0.0, 0.0, 0.5, dt) == Approx(125.0 / dt));
  // A pour that starts later adds nothing before its start.
  const std::vector<dem::Inserter> late = {pour(1000, 1000.0, 5.0)};
  CHECK(particle_steps_ahead(late, 10.0, 0.0, 4.0, dt) == Approx(40.0 / dt));
  // The quickstart's pour (3000 at 2000/s) seen at 0.15 s with 300 particles in: to the
  // 1.5 s pour end it adds 2700 over 1.35 s, then holds 3000 until 2.5 s. (The time-proportional
  // ETA this replaces assumed 2.35 s / 0.15 s = 15.7 times the work done; in particle-steps it is
  // 232 times.)
  dem::Inserter q = pour(3000, 2000.0, 0.0);
  dem::Inserter::State st = q.state();
  st.inserted = 300;
  q.set_state(st);
  const double ahead = (300.0 * 2.35 + 0.5 * 2700.0 * 1.35 + 2700.0 * 1.0) / dt;
  CHECK(particle_steps_ahead({q}, 300.0, 0.15, 2.5, dt) == Approx(ahead));
}
