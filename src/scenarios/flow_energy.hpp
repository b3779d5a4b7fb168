// Flow energy of a rheometer blade (thesis eq. 6.5) and the line fits of the fill-height study.
#pragma once

#include <vector>

namespace pstac::scenarios {

// dE/dh = T / (R tan|alpha|) + F (eq. 6.5), with F the axial force and T the axial torque of
// the powder on the blade, both counted positive when they resist the blade's motion, R the
// blade radius and alpha the helix angle (the sign of alpha only says up or down; the energy
// of a resisting powder is positive either way). It equals the power F |v_axial| + T |omega|
// divided by the descent rate |v_axial|, since |omega| / |v_axial| = 1 / (R tan|alpha|).
double energy_gradient(double force, double torque, double blade_radius, double helix_angle);

struct LineFit {
  double slope = 0.0, intercept = 0.0;
  bool valid = false;
};
// Least-squares line y = slope x + intercept (invalid for fewer than 2 distinct x).
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

// Normalised RMS difference (in %) of a curve y(x) from a reference yr(xr), over the x range
// both cover: RMS of y - yr (yr interpolated linearly at each x) divided by the range
// max(yr) - min(yr) of the reference there. Both x sequences must be monotone. Returns -1
// when they share fewer than 2 points.
double nrms_percent(const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<double>& xr, const std::vector<double>& yr);

} // namespace pstac::scenarios
