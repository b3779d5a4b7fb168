// Chung & Ooi (2011) tests 1-4: two-body impacts through contact_force() with velocity Verlet.
//
// Each case integrates one or two spheres (no gravity) with dem::integrate_impact (the impact
// scenario's two-body step: the solver's half_kick and drift, the contact built by
// sphere_sphere_contact()/sphere_wall_contact() and the force from contact_force()), and compares
// with closed forms and the digitised curves in data/. See README.md for the physics, tolerances
// and sources. Usage: validate_chung_ooi [--out DIR] [--data DIR]; exits 1 when any check fails.
#include "common/report.hpp"
#include "dem/contact/contact_law.hpp"
#include "dem/contact/pair_setup.hpp"
#include "dem/two_body_impact.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#ifndef PSTAC_CHUNG_OOI_DATA
#define PSTAC_CHUNG_OOI_DATA "data"
#endif

using namespace pstac;
using namespace pstac::dem;

namespace {

constexpr double kRigid = INFINITY; // Young's modulus of the rigid plane

// ---------------------------------------------------------------------------------------
// Reporting

using validation::Report;

double rel_error(double value, double reference) {
  return std::fabs(value - reference) / std::fabs(reference);
}

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

// ---------------------------------------------------------------------------------------
// Digitised data: "x y" or "x, y" rows, '#' comments, blank lines separate blocks (series).

using Curve = std::vector<std::pair<double, double>>;

std::vector<Curve> read_blocks(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    std::exit(2);
  }
  std::vector<Curve> blocks(1);
  std::string line;
  while (std::getline(in, line)) {
    for (char& ch : line)
      if (ch == ',') ch = ' ';
    std::istringstream ss(line);
    double x, y;
    if (line.find('#') != std::string::npos && !(ss >> x)) continue;
    ss.clear();
    ss.str(line);
    if (ss >> x >> y) {
      blocks.back().emplace_back(x, y);
    } else if (!blocks.back().empty()) {
      blocks.emplace_back(); // a blank line ends a block
    }
  }
  if (blocks.back().empty()) blocks.pop_back();
  return blocks;
}

// Piecewise-linear interpolation of a curve sorted by x; clamps outside its range.
double interpolate(const Curve& c, double x) {
  if (x <= c.front().first) return c.front().second;
  if (x >= c.back().first) return c.back().second;
  for (std::size_t i = 1; i < c.size(); ++i)
    if (x <= c[i].first) {
      const double s = (x - c[i - 1].first) / (c[i].first - c[i - 1].first);
      return c[i - 1].second + s * (c[i].second - c[i - 1].second);
    }
  return c.back().second;
}

// ---------------------------------------------------------------------------------------
// Materials and pair parameters

struct Solid {
  std::string name;
  double youngs;
  double poisson;
  double density;
};

double sphere_mass(double r, double rho) {
  return rho * 4.0 / 3.0 * kPi * r * r * r;
}

PairParams hertz_pair(const Solid& a, double e2, double nu2, double restitution, double mu,
                      TangentialLaw tangential) {
  PairParams p;
  p.normal = NormalLaw::Hertz;
  p.tangential = tangential;
  p.restitution = restitution;
  p.friction = mu;
  p.gt_ratio = 0.0; // Mindlin spring without tangential dashpot
  derive_pair_params(p, a.youngs, a.poisson, e2, nu2);
  return p;
}

// Linear law of eq. 6.1 with V_max = impact speed and Δ_max = 0.5 % of the diameter, so an
// undamped impact reaches exactly Δ_max.
PairParams linear_pair(const Solid& a, double restitution, double v_max) {
  PairParams p;
  p.normal = NormalLaw::Linear;
  p.restitution = restitution;
  p.friction = 0.0;
  p.v_max = v_max;
  p.delta_max_ratio = 0.005;
  derive_pair_params(p, a.youngs, a.poisson, kRigid, a.poisson);
  return p;
}

// Hertz closed forms for an elastic impact at relative normal speed v.
struct HertzClosedForm {
  double delta_max, force_max, contact_time;
};

HertzClosedForm hertz_closed_form(double e_star, double r_eq, double m_eq, double v) {
  const double k = 4.0 / 3.0 * e_star * std::sqrt(r_eq);
  const double delta_max = std::pow(15.0 * m_eq * v * v / (16.0 * e_star * std::sqrt(r_eq)), 0.4);
  // t_c = 2 (δ_max/v) ∫0^1 du / sqrt(1 - u^{5/2}) = 2 (δ_max/v) (2/5) B(2/5, 1/2).
  const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  return {delta_max, k * delta_max * std::sqrt(delta_max), 2.0 * integral * delta_max / v};
}

// ---------------------------------------------------------------------------------------
// Two-body integration

using Sample = ImpactSample;

// The solver's two-body step (dem::integrate_impact) with the outcome this program reads.
struct ImpactResult {
  Vec3 v, w;               // of sphere i after the contact (or at t_max)
  double contact_time = 0; // from the interpolated start to end of overlap
  double force_peak = 0;
  bool separated = false;
  std::vector<Sample> samples; // filled when asked
};

ImpactResult result_of(const ImpactTrace& t) {
  return {t.i.v, t.i.w, t.contact_time, t.force_peak, t.separated, t.samples};
}

// Sphere (radius r, mass m, solid-sphere inertia) hitting the plane z = 0 from above; it
// touches during the first step.
ImpactResult impact_plane(const PairParams& p, double r, double m, const Vec3& v0, double dt,
                          double t_max, bool keep_samples) {
  ImpactBody i, plane;
  i.radius = r;
  i.mass = m;
  i.v = v0;
  i.x = {0.0, 0.0, r + 0.5 * std::fabs(v0.z) * dt};
  return result_of(integrate_impact(p, i, plane, {dt, t_max, true, keep_samples}));
}

// Two equal free spheres approaching head-on at ±v along x (test 1).
ImpactResult impact_spheres(const PairParams& p, double r, double m, double v, double dt,
                            bool keep_samples) {
  ImpactBody i, j;
  i.radius = j.radius = r;
  i.mass = j.mass = m;
  i.x = {r + 0.5 * v * dt, 0, 0};
  j.x = {-r - 0.5 * v * dt, 0, 0};
  i.v = {-v, 0, 0};
  j.v = {v, 0, 0};
  return result_of(integrate_impact(p, i, j, {dt, 1e7 * dt, true, keep_samples}));
}

// ---------------------------------------------------------------------------------------
// CSV output

void write_csv(const std::string& path, const std::string& header,
               const std::vector<std::vector<double>>& rows) {
  std::ofstream out(path);
  out << header << "\n";
  out.precision(10);
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << row[i];
    out << "\n";
  }
}

void write_curve(const std::string& path, const std::string& header, const Curve& c) {
  std::vector<std::vector<double>> rows;
  for (const auto& [x, y] : c) rows.push_back({x, y});
  write_csv(path, header, rows);
}

// ---------------------------------------------------------------------------------------
// Tests 1 and 2: elastic normal impacts, Hertz.

// RMS of (simulated - digitised) at the digitised abscissae, and the digitised peak.
struct CurveError {
  double rms, peak;
};

CurveError curve_error(const Curve& reference, const Curve& simulated) {
  double sum = 0.0, peak = 0.0;
  for (const auto& [x, y] : reference) {
    const double d = interpolate(simulated, x) - y;
    sum += d * d;
    peak = std::fmax(peak, std::fabs(y));
  }
  return {std::sqrt(sum / reference.size()), peak};
}

void elastic_case(Report& rep, const std::string& name, const ImpactResult& r,
                  const HertzClosedForm& cf, const std::string& data_dir,
                  const std::string& out_dir, const std::string& tag) {
  rep.check(name, "peak_force", r.force_peak, cf.force_max, rel_error(r.force_peak, cf.force_max),
            0.02);
  rep.check(name, "contact_time", r.contact_time, cf.contact_time,
            rel_error(r.contact_time, cf.contact_time), 0.02);
  Curve f_t, f_d;
  for (const Sample& s : r.samples) {
    f_t.emplace_back(s.t * 1e6, s.force * 1e-3);
    if (s.t * 1e6 <= 0.5 * r.contact_time * 1e6) f_d.emplace_back(s.overlap * 1e6, s.force * 1e-3);
  }
  const Curve ref_t = read_blocks(data_dir + "/" + tag + "_force_vs_time_us_kN.dat").front();
  const Curve ref_d = read_blocks(data_dir + "/" + tag + "_force_vs_overlap_um_kN.dat").front();
  // value: RMS difference (kN) at the digitised points; reference: digitised peak (kN).
  const CurveError et = curve_error(ref_t, f_t);
  const CurveError ed = curve_error(ref_d, f_d);
  rep.info(name, "force_vs_time_rms_vs_digitised_kN", et.rms, et.peak, et.rms / et.peak);
  rep.info(name, "force_vs_overlap_rms_vs_digitised_kN", ed.rms, ed.peak, ed.rms / ed.peak);
  // Thin the samples for the CSV.
  Curve thin_t, thin_d;
  const std::size_t every = f_t.size() / 400 + 1;
  for (std::size_t i = 0; i < f_t.size(); i += every) thin_t.push_back(f_t[i]);
  for (std::size_t i = 0; i < f_d.size(); i += every) thin_d.push_back(f_d[i]);
  write_curve(out_dir + "/" + tag + "_force_vs_time_sim.csv", "time_us,force_kN", thin_t);
  write_curve(out_dir + "/" + tag + "_force_vs_overlap_sim.csv", "overlap_um,force_kN", thin_d);
  write_curve(out_dir + "/" + tag + "_force_vs_time_ref.csv", "time_us,force_kN", ref_t);
  write_curve(out_dir + "/" + tag + "_force_vs_overlap_ref.csv", "overlap_um,force_kN", ref_d);
}

void test1(Report& rep, const std::string& data_dir, const std::string& out_dir) {
  const Solid glass{"glass", 48e9, 0.20, 2800};
  const double r = 0.010, v = 10.0;
  const double m = sphere_mass(r, glass.density);
  PairParams p = hertz_pair(glass, glass.youngs, glass.poisson, 1.0, 0.35, TangentialLaw::Slider);
  const HertzClosedForm cf = hertz_closed_form(p.e_star, 0.5 * r, 0.5 * m, 2.0 * v);
  const ImpactResult res = impact_spheres(p, r, m, v, cf.contact_time / 2000.0, true);
  elastic_case(rep, "test1/glass", res, cf, data_dir, out_dir, "test1");
}

void test2(Report& rep, const std::string& data_dir, const std::string& out_dir) {
  const Solid al{"al_alloy", 70e9, 0.30, 2699};
  const double r = 0.10, v = 0.2;
  const double m = sphere_mass(r, al.density);
  PairParams p = hertz_pair(al, kRigid, 0.3, 1.0, 0.0, TangentialLaw::Slider);
  const HertzClosedForm cf = hertz_closed_form(p.e_star, r, m, v);
  const ImpactResult res =
      impact_plane(p, r, m, {0, 0, -v}, cf.contact_time / 2000.0, 10.0 * cf.contact_time, true);
  elastic_case(rep, "test2/al_alloy", res, cf, data_dir, out_dir, "test2");
}

// ---------------------------------------------------------------------------------------
// Test 3: normal restitution, e = 0 ... 1, linear and Hertz, two materials.

void test3(Report& rep) {
  const double r = 0.0025, v = 3.9;
  const std::vector<Solid> solids{{"al_oxide", 380e9, 0.23, 4000},
                                  {"cast_iron", 100e9, 0.25, 7000}};
  for (const Solid& s : solids) {
    const double m = sphere_mass(r, s.density);
    for (int law = 0; law < 2; ++law) {
      for (int k = 0; k <= 5; ++k) {
        const double e = 0.2 * k;
        const PairParams p = law == 0
                                 ? linear_pair(s, e, v)
                                 : hertz_pair(s, kRigid, s.poisson, e, 0.0, TangentialLaw::Slider);
        // Step: 1/2000 of the undamped contact time. (For Hertz at e = 0, α = 3536 and the
        // dashpot's time scale m/c is shorter than this step; the Fn >= 0 clamp keeps the
        // explicit step from reversing the motion, and the rebound still matches.)
        double t_c;
        if (law == 0) {
          t_c = kPi / std::sqrt(linear_stiffness(p, m, 2.0 * r) / m);
        } else {
          t_c = hertz_closed_form(p.e_star, r, m, v).contact_time;
        }
        const double dt = t_c / 2000.0;
        // e = 0 never separates (linear, critical damping) or leaves at ~1e-7 v (Hertz):
        // run 20 contact times and take the normal speed then.
        const ImpactResult res = impact_plane(p, r, m, {0, 0, -v}, dt, 20.0 * t_c, false);
        const double e_meas = std::fmax(res.v.z, 0.0) / v;
        const std::string name =
            "test3/" + s.name + "/" + (law == 0 ? "linear" : "hertz") + "/e=" + fmt("%.1f", e);
        rep.check(name, "restitution", e_meas, e, std::fabs(e_meas - e), 1e-3);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// Test 4: oblique impacts, Hertz + Mindlin tangential spring with history, and the same with
// the micro-slip law (Mindlin–Deresiewicz stiffness reduction, Masing unloading).

struct Oblique {
  double e_t;     // tangential restitution of the centre, v_t'/v_t
  double omega;   // final angular velocity, sign of C&O (contact-point speed = v_t + R ω)
  double rebound; // contact-point rebound angle atan((v_t' + R ω')/v_n'), degrees
  double e_n;
};

Oblique oblique(const PairParams& p, const Solid& s, double r, double speed, double angle_deg) {
  const double m = sphere_mass(r, s.density);
  const double a = angle_deg * kPi / 180.0;
  const double vt = speed * std::sin(a), vn = speed * std::cos(a);
  const HertzClosedForm cf = hertz_closed_form(p.e_star, r, m, vn);
  const ImpactResult res = impact_plane(p, r, m, {vt, 0.0, -vn}, cf.contact_time / 2000.0,
                                        10.0 * cf.contact_time, false);
  // Motion along +x on the plane z = 0: friction spins the sphere about +y; C&O's ω is
  // positive the other way (their contact-point speed is v_t + R ω).
  Oblique o;
  o.e_t = res.v.x / vt;
  o.omega = -res.w.y;
  o.e_n = res.v.z / vn;
  o.rebound = std::atan((res.v.x + r * o.omega) / res.v.z) * 180.0 / kPi;
  return o;
}

// Rigid-body theory for a sphere sliding throughout the impact (tan θ > 3.5 μ (1 + e)):
// v_t' = v_t - μ(1+e) v_n, ω' = -(5/2) μ (1+e) v_n / R (C&O sign), v_n' = e v_n.
Oblique rigid_sliding(double angle_deg, double speed, double mu, double e, double r) {
  const double a = angle_deg * kPi / 180.0;
  const double vt = speed * std::sin(a), vn = speed * std::cos(a);
  Oblique o;
  o.e_t = 1.0 - mu * (1.0 + e) * vn / vt;
  o.omega = -2.5 * mu * (1.0 + e) * vn / r;
  o.e_n = e;
  o.rebound = std::atan((o.e_t * vt + r * o.omega) / (e * vn)) * 180.0 / kPi;
  return o;
}

// `law` History gives the case names test4/MATERIAL/..., MicroSlip test4-microslip/MATERIAL/...
// Below the sliding regime, where the two laws differ, the RMS distance to each digitised
// curve is printed (INFO) so that the laws can be compared there.
void test4(Report& rep, const std::string& data_dir, const std::string& out_dir,
           TangentialLaw law) {
  const std::string tag = law == TangentialLaw::MicroSlip ? "test4-microslip" : "test4";
  const double r = 0.0025, speed = 3.9, mu = 0.092, e = 0.98;
  const std::vector<Solid> solids{{"al_oxide", 380e9, 0.23, 4000}, {"al_alloy", 70e9, 0.33, 2700}};
  const auto cor = read_blocks(data_dir + "/test4_tangential_COR_vs_angle.dat");
  const auto omg = read_blocks(data_dir + "/test4_final_angular_velocity_vs_angle.dat");
  const auto reb = read_blocks(data_dir + "/test4_rebound_angle_vs_angle.dat");
  const double sliding_from = 35.0; // degrees; the rigid-body sliding limit is 32.5°
  const double tol = 0.005;
  for (std::size_t si = 0; si < solids.size(); ++si) {
    const Solid& s = solids[si];
    const PairParams p = hertz_pair(s, kRigid, s.poisson, e, mu, law);
    std::map<double, Oblique> cache;
    auto at = [&](double angle) -> const Oblique& {
      auto it = cache.find(angle);
      if (it == cache.end()) it = cache.emplace(angle, oblique(p, s, r, speed, angle)).first;
      return it->second;
    };
    const std::string base = tag + "/" + s.name;
    // Against the digitised curves, at their own abscissae (so the reference is used as
    // digitised, not interpolated between points).
    struct Series {
      const std::vector<Curve>* blocks;
      const char* quantity;
      double Oblique::*field;
    };
    const Series series[] = {{&cor, "tangential_restitution", &Oblique::e_t},
                             {&omg, "final_angular_velocity", &Oblique::omega},
                             {&reb, "rebound_angle", &Oblique::rebound}};
    for (const Series& ser : series) {
      if (si >= ser.blocks->size()) continue; // no digitised curve for this material
      const Curve& ref = (*ser.blocks)[si];
      // A digitised curve carries an absolute reading error in plot units, so the curve
      // check is relative to the curve's full scale (its largest |y|); the pointwise relative
      // error is printed beside it. The pointwise physics check is the rigid-body one below.
      double full_scale = 0.0;
      for (const auto& pt : ref) full_scale = std::max(full_scale, std::fabs(pt.second));
      double stick_sq = 0.0;
      int stick_n = 0;
      for (const auto& [angle, y] : ref) {
        const double value = at(angle).*ser.field;
        const double yref = interpolate(ref, angle);
        const std::string name = base + "/theta=" + fmt("%.1f", angle);
        // The digitised spin curve departs from rigid-body sliding theory itself by up to
        // 2.4 % (pointwise) at 60-85 degrees, where gross sliding makes the theory exact for
        // a rigid sphere; the spin is judged against that theory (below) and its curve
        // errors are printed.
        const bool judged = ser.field != &Oblique::omega;
        if (angle > sliding_from && !judged) {
          rep.info(name, std::string(ser.quantity) + "_vs_curve_fullscale", value, yref,
                   std::fabs(value - yref) / full_scale);
          rep.info(name, std::string(ser.quantity) + "_vs_curve_pointwise", value, yref,
                   rel_error(value, yref));
          const Oblique th = rigid_sliding(angle, speed, mu, e, r);
          rep.info(name, std::string(ser.quantity) + "_digitised_vs_rigid_theory", yref,
                   th.*ser.field, rel_error(yref, th.*ser.field));
        } else if (angle > sliding_from) {
          rep.check(name, std::string(ser.quantity) + "_vs_curve_fullscale", value, yref,
                    std::fabs(value - yref) / full_scale, tol);
          rep.info(name, std::string(ser.quantity) + "_vs_curve_pointwise", value, yref,
                   rel_error(value, yref));
          // How far the digitised point itself is from rigid-body sliding theory, which the
          // simulation is checked against separately below.
          const Oblique th = rigid_sliding(angle, speed, mu, e, r);
          const double theory = th.*ser.field;
          rep.info(name, std::string(ser.quantity) + "_digitised_vs_rigid_theory", yref, theory,
                   rel_error(yref, theory));
        } else {
          rep.info(name, ser.quantity, value, yref, rel_error(value, yref));
          stick_sq += (value - yref) * (value - yref);
          ++stick_n;
        }
      }
      if (stick_n > 0)
        rep.info(base + "/theta<=35", std::string(ser.quantity) + "_rms_vs_curve",
                 std::sqrt(stick_sq / stick_n), 0.0, std::sqrt(stick_sq / stick_n) / full_scale);
    }
    // Rigid-body sliding limits where tan θ > 3.5 μ (1 + e).
    for (double angle : {40.0, 50.0, 60.0, 70.0, 80.0, 85.0}) {
      const double ta = std::tan(angle * kPi / 180.0);
      if (ta <= 3.5 * mu * (1.0 + e)) continue;
      const Oblique& o = at(angle);
      const double vn = speed * std::cos(angle * kPi / 180.0);
      const double et_rigid = 1.0 - mu * (1.0 + e) / ta;
      const double w_rigid = 2.5 * mu * (1.0 + e) * vn / r;
      const std::string name = base + "/theta=" + fmt("%.1f", angle);
      rep.check(name, "e_t_rigid_sliding", o.e_t, et_rigid, rel_error(o.e_t, et_rigid), tol);
      rep.check(name, "omega_rigid_sliding", std::fabs(o.omega), w_rigid,
                rel_error(std::fabs(o.omega), w_rigid), tol);
    }
    // Curves for the plot: simulated and rigid-body, 1° to 89°.
    std::vector<std::vector<double>> rows;
    for (int angle = 1; angle <= 89; ++angle) {
      const Oblique& o = at(angle);
      const double ta = std::tan(angle * kPi / 180.0);
      const double vn = speed * std::cos(angle * kPi / 180.0);
      const bool slides = ta > 3.5 * mu * (1.0 + e);
      const double et_rigid = slides ? 1.0 - mu * (1.0 + e) / ta : 5.0 / 7.0;
      const double w_rigid = slides ? -2.5 * mu * (1.0 + e) * vn / r
                                    : -(5.0 / 7.0) * speed * std::sin(angle * kPi / 180.0) / r;
      const double reb_rigid =
          std::atan((et_rigid * ta * vn + r * w_rigid) / (e * vn)) * 180.0 / kPi;
      rows.push_back(
          {double(angle), o.e_t, o.omega, o.rebound, o.e_n, et_rigid, w_rigid, reb_rigid});
    }
    const std::string prefix = law == TangentialLaw::MicroSlip ? "/test4_microslip_" : "/test4_";
    write_csv(out_dir + prefix + s.name + "_sim.csv",
              "angle_deg,e_t,omega_rad_s,rebound_deg,e_n,e_t_rigid,omega_rigid,rebound_rigid",
              rows);
    if (law != TangentialLaw::History) continue; // the reference curves once
    if (si < cor.size())
      write_curve(out_dir + "/test4_" + s.name + "_ref_e_t.csv", "angle_deg,e_t", cor[si]);
    if (si < omg.size())
      write_curve(out_dir + "/test4_" + s.name + "_ref_omega.csv", "angle_deg,omega_rad_s",
                  omg[si]);
    if (si < reb.size())
      write_curve(out_dir + "/test4_" + s.name + "_ref_rebound.csv", "angle_deg,rebound_deg",
                  reb[si]);
  }
}

} // namespace

int main(int argc, char** argv) {
  std::string out_dir = ".", data_dir = PSTAC_CHUNG_OOI_DATA;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out_dir = argv[++i];
    } else if (a == "--data" && i + 1 < argc) {
      data_dir = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--out DIR] [--data DIR]\n", argv[0]);
      return 2;
    }
  }
  std::filesystem::create_directories(out_dir);
  Report rep;
  test1(rep, data_dir, out_dir);
  test2(rep, data_dir, out_dir);
  test3(rep);
  test4(rep, data_dir, out_dir, TangentialLaw::History);
  test4(rep, data_dir, out_dir, TangentialLaw::MicroSlip);
  std::printf("%d of %d checks passed; curves in %s\n", rep.checks - rep.failures, rep.checks,
              out_dir.c_str());
  return rep.failures == 0 ? 0 : 1;
}
