// A blade program: constant-rate segments of travel along and spin about one axis (rheometer).
#pragma once

#include "mesh/motion.hpp"

#include <vector>

namespace pstac::mesh {

// Travel along `travel` (default: the axis itself, as a rheometer blade) and spin about the
// unit `axis` through `origin` (which travels with the body), in segments of constant axial speed
// and spin; at rest between and after segments. Segments may be appended while the body moves (a
// rheometer decides its approach once the powder has settled), as long as they start no earlier
// than the last one ends. The pose at t is the sum of whole segments in closed form, so no rounding
// accumulates step by step.
class ProgramMotion : public Motion {
public:
  struct Segment {
    double start = 0.0, end = 0.0; // s
    double axial_speed = 0.0;      // m/s along travel (negative: against it)
    double omega = 0.0;            // rad/s about axis (right-handed)
  };

  ProgramMotion(const Vec3& axis, const Vec3& origin);
  ProgramMotion(const Vec3& axis, const Vec3& origin, const Vec3& travel);
  std::string kind() const override { return "program"; }
  void advance(double t, double dt, const Load& load) override;
  // Throws InputError for a segment that starts before the previous one ends or has end < start.
  void append(const Segment& s);
  double end_time() const { return segments_.empty() ? 0.0 : segments_.back().end; }
  // Travel (along `travel`) and turned angle at time t (closed form).
  double travel_at(double t) const;
  double angle_at(double t) const;
  void set_time(double t);

private:
  Vec3 axis_, origin_, travel_;
  std::vector<Segment> segments_;
};

} // namespace pstac::mesh
