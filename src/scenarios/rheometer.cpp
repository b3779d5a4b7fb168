// Scenario "rheometer": a virtual FT4 downward test (thesis §6.3.3). The powder fills the
// vessel and settles while the blade waits above it; the blade then drops straight to just
// above the measured bed surface, optionally conditions the bed (down and up with the blade
// turning the other way, so its edges slice), and finally descends along its helix at the
// tip speed to the end height. Every step of the test adds this rank's blade force and torque
// to time bins; the bins are summed over ranks at the end, so the history does not depend on
// the rank count beyond round-off. Phases write their own run directories (fill/,
// conditioning/, test/); rheometer.csv and summary.json sit at the top.
#include "scenarios/rheometer.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "dem/gather.hpp"
#include "io/atomic_file.hpp"
#include "io/measured_data.hpp"
#include "io/timeseries_csv.hpp"
#include "mesh/generators_ft4.hpp"
#include "mesh/mesh_body.hpp"
#include "mesh/motion_program.hpp"
#include "scenarios/dem_check.hpp"
#include "scenarios/dem_run.hpp"
#include "scenarios/flow_energy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pstac::scenarios {

namespace {

using config::Dim;
using config::Type;

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "rheometer";
  s.help = "Virtual FT4 rheometer: downward test; blade force, torque and flow energy.";
  add_dem_schema(s);
  // The phases set the run length (fill + settle, approach, conditioning, test).
  make_duration_optional(s, "Not used by the rheometer: [rheometer] settle_time and the blade "
                            "programme set the run length.");
  auto& r = s.section("rheometer");
  r.help = "Vessel, blade and the test programme (thesis §6.3.3); [simulation] duration is "
           "not used: the phases set the run length.";
  r.keys = {
      config::choice("vessel", {"50mm", "25mm"}, "50mm", "Vessel bore (generators_ft4)."),
      config::choice("blade", {"48mm", "23.5mm"}, "48mm", "Impeller (generators_ft4)."),
      config::key("vessel_height", Type::Real, Dim::Length, "0",
                  "Vessel height (0: the generator's).", 0),
      config::key("vessel_material", Type::String, Dim::None, "vessel", "Material of the vessel."),
      config::key("blade_material", Type::String, Dim::None, "blade", "Material of the blade."),
      config::key("tip_speed", Type::Real, Dim::Velocity, "100mm/s", "Blade tip speed of the test.",
                  1e-6),
      config::key("helix_angle", Type::Real, Dim::Angle, "-5deg",
                  "Helix angle of the test (< 0: downward).", -1.5, -1e-3),
      config::key("settle_time", Type::Real, Dim::Time, "0.5s",
                  "Filling and settling before the blade moves (insertion must end before it).", 0),
      config::key("park_height", Type::Real, Dim::Length, "0",
                  "Blade bottom above the floor while the powder settles (0: the vessel rim).", 0),
      config::key("clearance", Type::Real, Dim::Length, "1mm",
                  "Blade bottom above the bed surface when the test starts.", 0),
      config::key("approach_speed", Type::Real, Dim::Velocity, "0.2m/s",
                  "Straight drop of the blade, without turning, to the start of the test.", 1e-6),
      config::key("end_height", Type::Real, Dim::Length, "4mm",
                  "Blade bottom above the floor at the end.", 0),
      config::key("conditioning", Type::Bool, Dim::None, "off",
                  "Condition the bed first: down and up at the tip speed, turning the other way."),
      config::key("conditioning_rest", Type::Real, Dim::Time, "50ms", "Rest after conditioning.",
                  0),
      config::key("sample_interval", Type::Real, Dim::Time, "5ms",
                  "Test time per row of rheometer.csv (force and torque are averages over it).",
                  1e-6),
      config::key("surface_fraction", Type::Real, Dim::None, "0.97",
                  "Bed surface: this quantile of particle tops within 0.8 of the bore radius.", 0.5,
                  1.0),
      config::existing_file("measured", "Measured data to compare with (docs/measured-data.md)."),
  };
  return s;
}

// Bed surface on every rank: a high quantile of the particle tops near the axis, so a few
// particles thrown up by the blade or the fill do not count. Particles above `below` (the
// blade's lowest point) are left out: after conditioning some ride on the blade.
double bed_surface(const dem::Solver& solver, double bore_radius, double quantile, double below) {
  const dem::GatheredParticles P = dem::gather_owned(solver, 0);
  std::vector<double> tops;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.flags[i] & dem::kFixed) continue;
    if (std::hypot(P.x[i].x, P.x[i].y) > 0.8 * bore_radius) continue;
    if (P.x[i].z + P.radius[i] > below) continue;
    tops.push_back(P.x[i].z + P.radius[i]);
  }
  double z = 0.0;
  int rank = 0;
  MPI_Comm_rank(solver.comm(), &rank);
  if (rank == 0 && !tops.empty()) {
    const std::size_t q =
        std::min(tops.size() - 1, static_cast<std::size_t>(quantile * tops.size()));
    std::nth_element(tops.begin(), tops.begin() + static_cast<long>(q), tops.end());
    z = tops[q];
  }
  MPI_Bcast(&z, 1, MPI_DOUBLE, 0, solver.comm());
  return z;
}

struct Bins {
  double t0 = 0.0, width = 0.0;
  std::vector<double> fz, tz, work; // integrals over each bin (this rank, then summed)
  std::vector<double> dt;           // time each bin covers
  void add(double t_mid, double f, double tq, double w, double dt_step) {
    const long b = static_cast<long>(std::floor((t_mid - t0) / width));
    if (b < 0) return;
    const auto i = static_cast<std::size_t>(b);
    if (i >= fz.size()) {
      fz.resize(i + 1);
      tz.resize(i + 1);
      work.resize(i + 1);
      dt.resize(i + 1);
    }
    fz[i] += f * dt_step;
    tz[i] += tq * dt_step;
    work[i] += w;
    dt[i] += dt_step;
  }
  void reduce(MPI_Comm comm) {
    long n = static_cast<long>(fz.size()), nmax = 0;
    MPI_Allreduce(&n, &nmax, 1, MPI_LONG, MPI_MAX, comm);
    // Every rank steps the same times: the bin durations are the same everywhere and are not
    // summed; the force, torque and work integrals are.
    dt.resize(static_cast<std::size_t>(nmax));
    for (auto* v : {&fz, &tz, &work}) {
      v->resize(static_cast<std::size_t>(nmax));
      MPI_Allreduce(MPI_IN_PLACE, v->data(), static_cast<int>(nmax), MPI_DOUBLE, MPI_SUM, comm);
    }
  }
};

// One rheometer run as a sequence of phases on the shared time loop: the vessel and blade
// are built, then fill(), condition() (optional) and test() step the solver, and results()
// turns the test's bins into the flow-energy history and summary.
class RheometerRun {
public:
  RheometerRun(const config::Config& cfg, const RunContext& ctx)
      : cfg_(cfg), ctx_(ctx),
        setup_(build_dem(cfg, ctx.comm,
                         {cfg.string(kR, "vessel_material"), cfg.string(kR, "blade_material")})),
        solver_(*setup_.solver) {
    int rank = 0;
    MPI_Comm_rank(ctx.comm, &rank);
    MPI_Comm_size(ctx.comm, &nranks_);
    root_ = rank == 0;
    build_bodies();
    top_ = cfg.string("output", "dir");
    dir_ = std::make_unique<io::RunDirectory>(top_, ctx.comm);
    if (root_) io::write_text_atomic(dir_->config_ini(), cfg.effective_ini());
  }

  RheometerOutcome run() {
    fill();
    bore_ = 0.5 * vs_.diameter;
    q_ = cfg_.real(kR, "surface_fraction");
    surface_ = bed_surface(solver_, bore_, q_, blade_bottom(solver_.time));
    summary_.set("bed.surface_after_fill_m", surface_);
    if (!(surface_ - cfg_.real(kR, "end_height") > 0.0))
      throw InputError(cfg_.source_file() + ": the bed surface (" + std::to_string(surface_ * 1e3) +
                       " mm) is below [rheometer] end_height");
    if (cfg_.boolean(kR, "conditioning")) condition();
    test();
    RheometerOutcome out = results();
    write_summary(out);
    return out;
  }

private:
  static constexpr const char* kR = "rheometer";

  // The FT4 vessel (fixed) and the blade on its motion programme, parked above the vessel.
  void build_bodies() {
    const auto& mats = solver_.materials();
    const int vessel_mat =
        mats.index(cfg_.string(kR, "vessel_material"), "[rheometer] vessel_material");
    const int blade_mat =
        mats.index(cfg_.string(kR, "blade_material"), "[rheometer] blade_material");
    vs_ = cfg_.string(kR, "vessel") == "50mm" ? mesh::ft4_vessel_50mm() : mesh::ft4_vessel_25mm();
    if (cfg_.real(kR, "vessel_height") > 0.0) vs_.height = cfg_.real(kR, "vessel_height");
    mesh::Ft4ImpellerSpec bs = cfg_.string(kR, "blade") == "48mm" ? mesh::ft4_impeller_48mm()
                                                                  : mesh::ft4_impeller_23_5mm();
    blade_radius_ = 0.5 * bs.diameter;
    if (!(blade_radius_ < 0.5 * vs_.diameter))
      throw InputError(cfg_.source_file() + ": [rheometer] the blade does not fit the vessel");
    park_ = cfg_.real(kR, "park_height") > 0.0 ? cfg_.real(kR, "park_height") : vs_.height;
    bs.center = {0.0, 0.0, park_ + 0.5 * bs.blade_height};
    const double skin = solver_.settings().skin;
    solver_.add_contributor(std::make_unique<mesh::MeshBody>(
        "vessel", mesh::make_ft4_vessel(vs_), vessel_mat,
        std::make_unique<mesh::ConstantMotion>(mesh::fixed_motion()), mats, skin, ctx_.comm));
    auto program = std::make_unique<mesh::ProgramMotion>(Vec3{0.0, 0.0, 1.0}, bs.center);
    blade_motion_ = program.get();
    auto blade_body = std::make_unique<mesh::MeshBody>(
        "blade", mesh::make_ft4_impeller(bs), blade_mat, std::move(program), mats, skin, ctx_.comm);
    blade_ = blade_body.get();
    solver_.add_contributor(std::move(blade_body));
    test_ = mesh::helical_rates(cfg_.real(kR, "tip_speed"), blade_radius_,
                                cfg_.real(kR, "helix_angle"));
  }

  double blade_bottom(double t) const { return park_ + blade_motion_->travel_at(t); }

  // Runs the time loop for `duration` into its own directory top/NAME.
  void phase(const std::string& name, double duration, const std::function<void()>& hook = {}) {
    setup_.duration = duration;
    io::RunDirectory sub(top_ / name, ctx_.comm);
    io::Summary s;
    const DemRunResult r = run_dem(cfg_, ctx_, setup_, sub, s, hook);
    if (root_) s.write(sub.summary_json());
    summary_.set("phases." + name + ".wall_time_s", r.wall_seconds);
    summary_.set("phases." + name + ".end_time_s", solver_.time);
    wall_ += r.wall_seconds;
  }

  // The powder fills the vessel and settles; every inserter must be done by then.
  void fill() {
    phase("fill", cfg_.real(kR, "settle_time"));
    for (const auto& ins : solver_.inserters())
      if (!ins.finished())
        throw InputError(cfg_.source_file() + ": [insert." + ins.spec().name +
                         "] is still inserting at the end of [rheometer] settle_time");
  }

  // Drops the blade straight from where it is to `clearance` above the surface; returns when.
  double add_approach(double surface) {
    const double approach = cfg_.real(kR, "approach_speed");
    const double t = solver_.time, from = blade_bottom(t),
                 to = surface + cfg_.real(kR, "clearance");
    if (to > from)
      throw InputError(cfg_.source_file() + ": the bed surface is above the parked "
                                            "blade; raise [rheometer] park_height");
    const double dur = (from - to) / approach;
    blade_motion_->append({t, t + dur, -approach, 0.0});
    return t + dur;
  }

  // The same helix, turning the other way: the blade's edges slice instead of pushing. Then
  // straight up to the park height, out of the powder, and at rest until the phase ends.
  void condition() {
    const double t1 = add_approach(surface_);
    const double travel = surface_ + cfg_.real(kR, "clearance") - cfg_.real(kR, "end_height");
    const double down = travel / std::fabs(test_.axial_speed);
    blade_motion_->append({t1, t1 + down, test_.axial_speed, -test_.omega});
    blade_motion_->append({t1 + down, t1 + 2 * down, -test_.axial_speed, test_.omega});
    const double t2 = t1 + 2 * down;
    const double rise = (park_ - blade_bottom(t2)) / cfg_.real(kR, "approach_speed");
    blade_motion_->append({t2, t2 + rise, cfg_.real(kR, "approach_speed"), 0.0});
    phase("conditioning",
          blade_motion_->end_time() - solver_.time + cfg_.real(kR, "conditioning_rest"));
    surface_ = bed_surface(solver_, bore_, q_, blade_bottom(solver_.time));
    summary_.set("bed.surface_after_conditioning_m", surface_);
  }

  // The downward test along the helix to the end height; every step adds this rank's blade
  // force, torque and work to the time bins, summed over ranks at the end.
  void test() {
    t_start_ = add_approach(surface_);
    const double travel = surface_ + cfg_.real(kR, "clearance") - cfg_.real(kR, "end_height");
    t_end_ = t_start_ + travel / std::fabs(test_.axial_speed);
    blade_motion_->append({t_start_, t_end_, test_.axial_speed, test_.omega});
    bins_.t0 = t_start_;
    bins_.width = cfg_.real(kR, "sample_interval");
    const double sign_w = test_.omega >= 0.0 ? 1.0 : -1.0;
    const double dt = solver_.settings().dt;
    auto probe = [&] {
      // The force of the last step acted from time - dt to time; the blade's rates are those
      // of that interval (velocity() is already the next interval's at a segment change).
      const double tm = solver_.time - 0.5 * dt;
      if (tm < t_start_ || tm > t_end_) return;
      const double f_res = blade_->local_force().z;            // powder pushes the blade up
      const double t_res = -sign_w * blade_->local_torque().z; // and brakes its turning
      const double work =
          (f_res * std::fabs(test_.axial_speed) + t_res * std::fabs(test_.omega)) * dt;
      bins_.add(tm, f_res, t_res, work, dt);
    };
    phase("test", t_end_ - solver_.time + 0.5 * dt, probe);
    bins_.reduce(ctx_.comm);
  }

  // The bins as force, torque, dE/dh (eq. 6.5) and cumulative energy against blade height;
  // rank 0 writes them to rheometer.csv.
  RheometerOutcome results() {
    RheometerOutcome out;
    out.dir = top_.string();
    std::unique_ptr<io::TimeSeriesWriter> csv;
    if (root_)
      csv = std::make_unique<io::TimeSeriesWriter>(
          dir_->root() / "rheometer.csv", std::vector<io::Column>{{"time", "s"},
                                                                  {"height", "m"},
                                                                  {"force", "N"},
                                                                  {"torque", "N m"},
                                                                  {"energy_gradient", "J/m"},
                                                                  {"energy", "J"}});
    const double alpha = cfg_.real(kR, "helix_angle");
    double e = 0.0;
    for (std::size_t i = 0; i < bins_.fz.size(); ++i) {
      if (!(bins_.dt[i] > 0.0)) continue;
      const double t_mid = bins_.t0 + (i + 0.5) * bins_.width;
      const double f = bins_.fz[i] / bins_.dt[i], tq = bins_.tz[i] / bins_.dt[i];
      e += bins_.work[i];
      out.height.push_back(blade_bottom(std::min(t_mid, t_end_)));
      out.force.push_back(f);
      out.torque.push_back(tq);
      out.gradient.push_back(energy_gradient(f, tq, blade_radius_, alpha));
      out.energy.push_back(e);
      if (csv) csv->append({t_mid, out.height.back(), f, tq, out.gradient.back(), e});
    }
    if (csv) csv->close();
    out.total_energy = e;
    out.wall_seconds = wall_;
    return out;
  }

  void write_summary(const RheometerOutcome& out) {
    const double tip = cfg_.real(kR, "tip_speed");
    summary_.set("scenario", "rheometer");
    summary_.set("ranks", nranks_);
    // Owned particles summed over ranks: the local store may also hold copies of other ranks'.
    long owned = static_cast<long>(solver_.owned_indices().size()), total = 0;
    MPI_Allreduce(&owned, &total, 1, MPI_LONG, MPI_SUM, ctx_.comm);
    summary_.set("particles", total);
    summary_.set("time_step_s", solver_.settings().dt);
    summary_.set("bed.surface_m", surface_);
    summary_.set("blade.radius_m", blade_radius_);
    summary_.set("blade.tip_speed_m_per_s", tip);
    summary_.set("blade.helix_angle_rad", cfg_.real(kR, "helix_angle"));
    summary_.set("blade.omega_rad_per_s", test_.omega);
    summary_.set("blade.axial_speed_m_per_s", test_.axial_speed);
    summary_.set("test.start_height_m", blade_bottom(t_start_));
    summary_.set("test.end_height_m", blade_bottom(t_end_));
    summary_.set("test.samples", out.height.size());
    summary_.set("flow_energy_J", out.total_energy);
    const LineFit fit = fit_line(out.height, out.gradient);
    summary_.set("energy_gradient_fit.slope_J_per_m2", fit.slope);
    summary_.set("energy_gradient_fit.intercept_J_per_m", fit.intercept);
    summary_.set("wall_time_s", wall_);
    if (cfg_.has(kR, "measured")) summary_.set("measured_file", cfg_.string(kR, "measured"));
    if (!root_) return;
    summary_.write(dir_->summary_json());
    if (ctx_.nested) return;
    std::printf("pstac: flow energy %.4g mJ over %.2f mm of blade travel (tip speed %.0f mm/s, "
                "%.2f rad/s, %.2f mm/s down)\n",
                out.total_energy * 1e3, (blade_bottom(t_start_) - blade_bottom(t_end_)) * 1e3,
                tip * 1e3, test_.omega, -test_.axial_speed * 1e3);
    std::printf("pstac: results in %s; plot: /usr/bin/python3 scripts/plot_rheometer.py %s\n",
                dir_->root().c_str(), dir_->root().c_str());
  }

  const config::Config& cfg_;
  const RunContext& ctx_;
  DemSetup setup_;
  dem::Solver& solver_;
  bool root_ = false;
  int nranks_ = 1;
  mesh::Ft4VesselSpec vs_;
  double blade_radius_ = 0.0, park_ = 0.0;
  mesh::ProgramMotion* blade_motion_ = nullptr;
  mesh::MeshBody* blade_ = nullptr;
  mesh::HelicalRates test_{};
  std::filesystem::path top_;
  std::unique_ptr<io::RunDirectory> dir_;
  io::Summary summary_;
  double wall_ = 0.0, bore_ = 0.0, q_ = 0.0, surface_ = 0.0, t_start_ = 0.0, t_end_ = 0.0;
  Bins bins_;
};

RheometerOutcome run(const config::Config& cfg, const RunContext& ctx) {
  return RheometerRun(cfg, ctx).run();
}

} // namespace

const config::Schema& rheometer_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

int rheometer_run(const config::Config& cfg, const RunContext& ctx) {
  run(cfg, ctx);
  return 0;
}

// The vessel and blade are generated at the start of the run; the check builds the rest.
int rheometer_check(const config::Config& cfg, const RunContext& ctx) {
  return check_dem(
      cfg, ctx,
      {cfg.string("rheometer", "vessel_material"), cfg.string("rheometer", "blade_material")});
}

RheometerOutcome rheometer_experiment(const config::Config& cfg, const RunContext& ctx) {
  return run(cfg, ctx);
}

} // namespace pstac::scenarios
