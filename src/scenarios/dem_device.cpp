#include "scenarios/dem_device.hpp"

#include "core/error.hpp"
#include "dem/bonds.hpp"
#include "dem/gather.hpp"
#include "mesh/mesh_body.hpp"
#include "parallel/node_rank.hpp"
#include "scenarios/bond_setup.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <utility>

#if PSTAC_WITH_CUDA
#include "decomposed_run.hpp"
#include "device_dem.hpp"
#include "device_info.hpp"
#endif

namespace pstac::scenarios {

namespace {

#if PSTAC_WITH_CUDA
class CudaStepper final : public DeviceStepper {
public:
  CudaStepper(dem::Solver& solver, int device)
      : solver_(solver), device_(device),
        dev_(solver.domain(), solver.materials().pairs, solver.materials().count(), solver.walls(),
             settings(solver.settings())) {
    // Meshes (select_backend has checked that every contributor is a mesh whose motion is a
    // function of time): the device holds their geometry, the host keeps evaluating their
    // motions and hands the device each step's pose.
    for (const auto& c : solver.contributors()) {
      if (auto* b = dynamic_cast<dem::BondSet*>(c.get())) {
        bonds_ = b; // the device evaluates them; the set holds their state between stretches
        continue;
      }
      auto* body = dynamic_cast<mesh::MeshBody*>(c.get());
      bodies_.push_back(body);
      dev_.add_mesh(body->reference().view(), body->mesh().view(), body->material(),
                    body->motion().moves());
    }
    if (!bodies_.empty())
      dev_.set_mesh_states([this](long k, cuda::MeshStepState* out) { mesh_states(k, out); });
    upload_from_solver(); // springs too (a restart's)
    // The solver holds this very state until the device steps: a host step before that (a
    // bonding at t = 0) must not take the unstepped device's empty springs for the solver's.
    last_on_host_ = true;
  }

  void step(long n) override {
    // A step that inserts (a pour's batch) runs on the host solver: the state goes there
    // and comes back with the new particles and every pair and wall spring.
    long done = 0;
    while (done < n) {
      const long k = solver_.steps_before_insertion(n - done);
      if (k > 0) run_on_device(k);
      done += k;
      if (done == n) break;
      host_step({});
      ++done;
    }
  }
  void host_step(const std::function<void()>& after) override {
    hand_back(solver_);
    solver_.step();
    if (after) after();
    dev_.set_walls(solver_.walls());
    upload_from_solver();
    lost_before_ = solver_.lost();
    ++host_steps_;
    fresh_ = false;
    last_on_host_ = true;
  }
  const dem::ParticleStore& particles() override {
    if (!fresh_) dev_.download(state_);
    fresh_ = true;
    return state_;
  }
  std::size_t size() const override { return dev_.size(); }
  dem::Solver::Energies energies() override {
    // The sums of Solver::energies(), over the downloaded state.
    const dem::ParticleStore& P = particles();
    dem::Solver::Energies e;
    const Vec3 g = solver_.settings().gravity;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.flags[i] & dem::kFixed) continue;
      e.translational += 0.5 * P.mass[i] * norm2(P.v[i]);
      e.rotational += 0.5 * P.inertia[i] * norm2(P.w[i]);
      e.gravitational -= P.mass[i] * dot(g, P.x[i]);
    }
    return e;
  }
  double max_speed() override {
    double v = 0.0;
    for (const Vec3& u : particles().v) v = std::max(v, norm(u));
    return v;
  }
  // After a host step the device has not evaluated forces yet: the loads are the solver's.
  std::vector<Vec3> wall_forces() override {
    return last_on_host_ ? solver_.wall_forces() : dev_.wall_forces();
  }
  // Lost before the last upload (counted by the host) plus lost on the device since.
  long lost() const override { return lost_before_ + dev_.stats().lost - lost_at_upload_; }
  long neighbor_builds() const override { return dev_.stats().builds; }
  std::string device() const override { return cuda::device_description(device_); }
  void hand_back(dem::Solver& solver) override {
    // After a host step the solver holds this very state (the device has not stepped since).
    if (last_on_host_ && &solver == &solver_) return;
    dem::ContactRows rows;
    std::vector<dem::ContactHistory> walls;
    if (last_on_host_)
      solver_.owned_histories(rows, walls); // in the order of particles(): the upload's
    else
      dev_.download_histories(rows, walls); // in the order of particles()
    const long lost_now = lost();
    solver.adopt_particles(particles(), std::move(walls), std::move(rows), lost_now);
    lost_before_ = lost_now;
    lost_at_upload_ = dev_.stats().lost;
  }
  long host_steps() const override { return host_steps_; }
  std::vector<std::pair<std::string, double>> phase_seconds() const override {
    const cuda::DeviceStats st = dev_.stats();
    return {{"mesh_states", st.mesh_state_s},
            {"launch", st.launch_s},
            {"wait", st.wait_s},
            {"rebuild", st.rebuild_s}};
  }
  std::vector<std::pair<std::string, double>> kernel_us_per_step() const override {
    const cuda::DeviceStats st = dev_.stats();
    if (st.timed_steps == 0) return {};
    const double per = 1e6 / static_cast<double>(st.timed_steps);
    return {{"kick_drift", st.kernel_s[0] * per},
            {"mesh_motion", st.kernel_s[1] * per},
            {"pair_forces", st.kernel_s[2] * per},
            {"mesh_forces", st.kernel_s[3] * per},
            {"timed_steps", static_cast<double>(st.timed_steps)}};
  }

private:
  // The solver's owned particles (not the ghosts: periodic images) with their springs.
  void upload_from_solver() {
    dem::ContactRows rows;
    std::vector<dem::ContactHistory> walls;
    solver_.owned_histories(rows, walls);
    dev_.upload(dem::owned_particles(solver_), rows, walls, solver_.forces_valid());
    if (!bonds_) return;
    std::vector<cuda::DeviceDem::Bond> list;
    list.reserve(bonds_->bonds().size());
    for (const dem::Bond& b : bonds_->bonds()) list.push_back({b.lo, b.hi, b.state});
    dev_.set_bonds(list, bonds_->parallel() ? &bonds_->parallel_params() : nullptr);
    bonds_since_ = solver_.time;
    adopted_breaks_.clear(); // the device counts breaks afresh from here
  }

  // The device's bonds into the host's BondSet (counts for the time series, lines for the
  // snapshots, the checkpoint): the intact ones replace the set's, the newly broken are
  // counted and recorded with the time of the step that broke them.
  void sync_bonds() {
    if (!bonds_) return;
    std::vector<cuda::DeviceDem::Bond> intact;
    std::vector<cuda::DeviceDem::BondBreak> broken;
    dev_.download_bonds(intact, broken);
    std::vector<dem::Bond> kept;
    kept.reserve(intact.size());
    for (const auto& b : intact) kept.push_back({b.lo, b.hi, b.state});
    std::vector<std::pair<std::int64_t, dem::BondBreak>> fresh;
    for (const auto& b : broken)
      if (adopted_breaks_.insert({b.lo, b.hi}).second)
        fresh.push_back(
            {b.lo,
             {b.x, bonds_since_ + static_cast<double>(b.step) * solver_.settings().dt, b.tension}});
    bonds_->adopt(std::move(kept), fresh);
  }

  void run_on_device(long n) {
    // The times of this stretch, summed step by step as dem::Solver::step() does.
    const double dt = solver_.settings().dt;
    times_.assign(1, solver_.time);
    for (long k = 1; k <= n; ++k) times_.push_back(times_.back() + dt);
    posed_ = -1;
    dev_.run(n);
    sync_bonds();
    solver_.time = times_[n];
    solver_.steps += n;
    solver_.walls() = dev_.walls();
    last_on_host_ = false;
    if (!bodies_.empty()) {
      // The bodies where the CPU would leave them, with the load of the last step.
      for (mesh::MeshBody* b : bodies_) {
        if (posed_ != n) b->advance_pose(times_[n], dt);
        b->sync_geometry(); // the host's copy of the mesh only now (snapshots, probes)
      }
      const std::vector<cuda::MeshLoad> loads = dev_.mesh_loads();
      for (std::size_t m = 0; m < bodies_.size(); ++m)
        bodies_[m]->set_step_load(loads[m].force, loads[m].torque,
                                  static_cast<std::size_t>(loads[m].contacts));
    }
    fresh_ = false;
  }

  // Every mesh after k steps of the current stretch (MeshBody::advance(): the CPU's pose,
  // surface velocity, torque point and point tolerance at that time). The host's copy of the
  // mesh is not re-posed each step (its normals cost more than the device's step of a small
  // bed): the device moves its own copy.
  void mesh_states(long k, cuda::MeshStepState* out) {
    if (k != posed_)
      for (mesh::MeshBody* b : bodies_) b->advance_pose(times_.at(k), solver_.settings().dt);
    posed_ = k;
    for (std::size_t m = 0; m < bodies_.size(); ++m) {
      mesh::MeshBody& b = *bodies_[m];
      out[m].pose = b.motion().pose();
      out[m].velocity = b.motion().velocity();
      out[m].torque_point = b.torque_point();
      out[m].point_tolerance = b.posed_point_tolerance();
    }
  }

  static cuda::DeviceSettings settings(const dem::SolverSettings& s) {
    return cuda::device_settings(s);
  }

  dem::Solver& solver_;
  int device_;
  cuda::DeviceDem dev_;
  std::vector<mesh::MeshBody*> bodies_; // the solver's contributors, in order
  dem::BondSet* bonds_ = nullptr;       // the solver's bonds, if any (evaluated here)
  double bonds_since_ = 0.0;            // the solver's time at the last set_bonds()
  std::set<std::pair<std::int64_t, std::int64_t>> adopted_breaks_; // counted in bonds_ already
  std::vector<double> times_; // solver time after k steps of the current stretch
  long posed_ = -1;           // k the bodies were last advanced to
  dem::ParticleStore state_;
  bool fresh_ = false;
  long lost_before_ = 0, lost_at_upload_ = 0;
  long host_steps_ = 0;       // insertion steps the host ran
  bool last_on_host_ = false; // the last step ran on the host (the device not stepped since)
};

// A rank's subdomain on its GPU; every query is collective, as the CPU solver's are.
class DecomposedCudaStepper final : public DeviceStepper {
public:
  DecomposedCudaStepper(dem::Solver& solver, int device)
      : solver_(solver), device_(device), run_(solver) {}

  void step(long n) override {
    run_.step(n);
    fresh_ = false;
  }
  const dem::ParticleStore& particles() override {
    if (!fresh_) {
      run_.pull();
      state_ = dem::owned_particles(solver_);
    }
    fresh_ = true;
    return state_;
  }
  std::size_t size() const override { return static_cast<std::size_t>(solver_.particle_count()); }
  dem::Solver::Energies energies() override {
    run_.pull();
    return solver_.energies();
  }
  double max_speed() override {
    run_.pull();
    return solver_.max_speed();
  }
  std::vector<Vec3> wall_forces() override {
    const std::vector<Vec3> local = run_.local_wall_forces();
    std::vector<double> sum(3 * local.size());
    MPI_Allreduce(local.data(), sum.data(), static_cast<int>(sum.size()), MPI_DOUBLE, MPI_SUM,
                  solver_.comm());
    std::vector<Vec3> out(local.size());
    for (std::size_t w = 0; w < out.size(); ++w)
      out[w] = {sum[3 * w], sum[3 * w + 1], sum[3 * w + 2]};
    return out;
  }
  long lost() const override { return solver_.lost(); }
  long neighbor_builds() const override { return solver_.neighbor_builds(); }
  long host_steps() const override { return run_.host_rebuilds(); }
  std::string device() const override { return cuda::device_description(device_); }
  void hand_back(dem::Solver& solver) override {
    (void)solver; // it is the solver this run steps: the state only has to come down
    run_.pull();
  }

private:
  dem::Solver& solver_;
  int device_;
  cuda::DecomposedDeviceRun run_;
  dem::ParticleStore state_;
  bool fresh_ = false;
};

#endif

} // namespace

std::unique_ptr<DeviceStepper> select_backend(const std::string& backend, dem::Solver& solver,
                                              MPI_Comm comm, bool verbose) {
  if (backend == "cpu") return nullptr;
  const bool decomposed_asked = backend == "cuda-decomposed";
  const bool asked = backend == "cuda" || decomposed_asked;
  // Why the device path cannot take this run (empty: it can).
  std::string why;
  int nranks = 1;
  MPI_Comm_size(comm, &nranks);
  bool gpu_present = false;
#if PSTAC_WITH_CUDA
  gpu_present = cuda::device_count() > 0;
  if (!gpu_present) why = "no CUDA device is visible (check the driver and CUDA_VISIBLE_DEVICES)";
#else
  why = "this pstac was built without CUDA (configure where nvcc is found, "
        "PSTAC_ENABLE_CUDA=ON)";
#endif
  // The micro-slip law's branch state (ContactHistory::microslip) has no device storage yet.
  {
    const dem::MaterialTable& mt = solver.materials();
    for (const dem::PairParams& pp : mt.pairs)
      if (pp.defined && pp.tangential == dem::TangentialLaw::MicroSlip)
        why = "tangential = microslip is not on the device yet (its branch state has no device "
              "storage); use backend = cpu";
  }

  for (const auto& c : solver.contributors()) {
    if (!why.empty()) break;
    if (dynamic_cast<const dem::BondSet*>(c.get())) {
      if (nranks > 1 || decomposed_asked)
        why = "bonds on several ranks are not on the device yet (the decomposed GPU path has no "
              "bonds): run on one rank or backend = cpu";
      continue;
    }
    const auto* body = dynamic_cast<const mesh::MeshBody*>(c.get());
    if (!body)
      why = "the body " + c->name() + " is not a mesh and has no device path";
    else if (body->motion().needs_load())
      why = "mesh '" + body->name() +
            "' has a force-controlled motion (its pose depends on the load), which the device "
            "path does not integrate";
  }
#if PSTAC_WITH_CUDA
  if (why.empty() && solver.contributors().size() - (bond_set(solver) ? 1 : 0) >
                         static_cast<std::size_t>(cuda::kMaxMeshes))
    why = "more than " + std::to_string(cuda::kMaxMeshes) + " meshes";
#endif
  if (why.empty() && (nranks > 1 || decomposed_asked) && !solver.contributors().empty())
    why = "meshes on several ranks are not on the device yet (the decomposed GPU path has no "
          "mesh contacts)";
  // A pour's batches are inserted on the host and the state goes back up with its pair and
  // wall springs; mesh springs (single rank) are not carried across yet.
  if (why.empty() && solver.inserting() && !solver.contributors().empty()) {
    const dem::MaterialTable& mt = solver.materials();
    for (const auto& c : solver.contributors()) {
      const auto* body = dynamic_cast<const mesh::MeshBody*>(c.get());
      if (!body) continue; // the bonds
      const int mm = body->material();
      for (int k = 0; k < mt.count(); ++k) {
        const dem::PairParams& pp = mt.pairs[k * mt.count() + mm];
        if (pp.tangential == dem::TangentialLaw::History ||
            pp.rolling == dem::RollingLaw::ElasticPlastic)
          why = "a pour with tangential history on a mesh (mesh springs are not carried across "
                "the host's insertion steps yet)";
      }
    }
  }
  if (!why.empty()) {
    if (asked) throw InputError("[simulation] backend = cuda: " + why);
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    // Without a GPU, auto is the CPU and needs no comment; with one, say why it is unused.
    if (verbose && rank == 0 && gpu_present)
      std::printf("pstac: backend auto: running on the CPU (%s)\n", why.c_str());
    return nullptr;
  }
#if PSTAC_WITH_CUDA
  const int id = cuda::select_device_for_rank(parallel::node_local_rank(comm));
  std::unique_ptr<DeviceStepper> stepper;
  if (nranks > 1 || decomposed_asked)
    stepper = std::make_unique<DecomposedCudaStepper>(solver, id);
  else
    stepper = std::make_unique<CudaStepper>(solver, id);
  if (verbose)
    std::printf("pstac: backend cuda on %s%s\n", stepper->device().c_str(),
                nranks > 1 || decomposed_asked ? " (each rank its subdomain; rebuilds on the host)"
                                               : "");
  return stepper;
#else
  return nullptr;
#endif
}

} // namespace pstac::scenarios
