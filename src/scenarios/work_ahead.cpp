#include "scenarios/work_ahead.hpp"

#include <algorithm>

namespace pstac::scenarios {

namespace {

// Particle-seconds that one unfinished inserter adds between `now` and `end`.
double added_particle_seconds(const dem::Inserter& ins, double now, double end) {
  const dem::InsertSpec& s = ins.spec();
  const double start = std::max(now, s.start);
  if (start >= end) return 0.0;
  const double left = static_cast<double>(std::max(0L, s.count - ins.inserted()));
  if (s.mode != dem::InsertSpec::Mode::Pour || s.rate <= 0.0) return left * (end - start);
  // A pour grows linearly until its last particle is in, then stays at full count.
  const double pour_end = std::min(end, start + left / s.rate);
  const double added = s.rate * (pour_end - start);
  return 0.5 * added * (pour_end - start) + added * (end - pour_end);
}

} // namespace

double particle_steps_ahead(const std::vector<dem::Inserter>& inserters, double count, double now,
                            double end, double dt) {
  if (end <= now || dt <= 0.0) return 0.0;
  double particle_seconds = count * (end - now);
  for (const auto& ins : inserters)
    if (!ins.finished()) particle_seconds += added_particle_seconds(ins, now, end);
  return particle_seconds / dt;
}

} // namespace pstac::scenarios
