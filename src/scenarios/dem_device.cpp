#include "scenarios/dem_device.hpp"

#include "core/error.hpp"
#include "dem/gather.hpp"
#include "mesh/mesh_body.hpp"

#include <algorithm>
#include <cstdio>

#if PSTAC_WITH_CUDA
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
      auto* body = dynamic_cast<mesh::MeshBody*>(c.get());
      bodies_.push_back(body);
      dev_.add_mesh(body->reference().view(), body->mesh().view(), body->material(),
                    body->motion().moves());
    }
    if (!bodies_.empty())
      dev_.set_mesh_states([this](long k, cuda::MeshStepState* out) { mesh_states(k, out); });
    dev_.upload(dem::owned_particles(solver)); // not the ghosts (periodic images)
  }

  void step(long n) override {
    // The times of this stretch, summed step by step as dem::Solver::step() does.
    const double dt = solver_.settings().dt;
    times_.assign(1, solver_.time);
    for (long k = 1; k <= n; ++k) times_.push_back(times_.back() + dt);
    posed_ = -1;
    dev_.run(n);
    solver_.time = times_[n];
    solver_.steps += n;
    solver_.walls() = dev_.walls();
    if (!bodies_.empty()) {
      // The bodies where the CPU would leave them, with the load of the last step.
      if (posed_ != n)
        for (mesh::MeshBody* b : bodies_) b->advance(times_[n], dt);
      const std::vector<cuda::MeshLoad> loads = dev_.mesh_loads();
      for (std::size_t m = 0; m < bodies_.size(); ++m)
        bodies_[m]->set_step_load(loads[m].force, loads[m].torque,
                                  static_cast<std::size_t>(loads[m].contacts));
    }
    fresh_ = false;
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
  std::vector<Vec3> wall_forces() override { return dev_.wall_forces(); }
  long lost() const override { return dev_.stats().lost; }
  long neighbor_builds() const override { return dev_.stats().builds; }
  std::string device() const override { return cuda::device_description(device_); }

private:
  // Every mesh after k steps of the current stretch (MeshBody::advance(): the CPU's pose,
  // surface velocity, torque point and point tolerance at that time).
  void mesh_states(long k, cuda::MeshStepState* out) {
    if (k != posed_)
      for (mesh::MeshBody* b : bodies_) b->advance(times_.at(k), solver_.settings().dt);
    posed_ = k;
    for (std::size_t m = 0; m < bodies_.size(); ++m) {
      const mesh::MeshBody& b = *bodies_[m];
      out[m].pose = b.motion().pose();
      out[m].velocity = b.motion().velocity();
      out[m].torque_point = b.torque_point();
      out[m].point_tolerance = b.mesh().point_tolerance();
    }
  }

  static cuda::DeviceSettings settings(const dem::SolverSettings& s) {
    cuda::DeviceSettings d;
    d.dt = s.dt;
    d.gravity = s.gravity;
    d.rotation = s.rotation;
    d.skin = s.skin;
    d.interval_rebuild = s.rebuild == dem::NeighborList::Mode::Interval;
    d.rebuild_interval = s.rebuild_interval;
    return d;
  }

  dem::Solver& solver_;
  int device_;
  cuda::DeviceDem dev_;
  std::vector<mesh::MeshBody*> bodies_; // the solver's contributors, in order
  std::vector<double> times_;           // solver time after k steps of the current stretch
  long posed_ = -1;                     // k the bodies were last advanced to
  dem::ParticleStore state_;
  bool fresh_ = false;
};

int local_rank(MPI_Comm comm) {
  MPI_Comm node;
  MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int r = 0;
  MPI_Comm_rank(node, &r);
  MPI_Comm_free(&node);
  return r;
}
#endif

} // namespace

std::unique_ptr<DeviceStepper> select_backend(const std::string& backend, dem::Solver& solver,
                                              MPI_Comm comm, bool verbose) {
  if (backend == "cpu") return nullptr;
  const bool asked = backend == "cuda";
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
  for (const auto& c : solver.contributors()) {
    if (!why.empty()) break;
    const auto* body = dynamic_cast<const mesh::MeshBody*>(c.get());
    if (!body)
      why = "the body " + c->name() + " is not a mesh and has no device path";
    else if (body->motion().needs_load())
      why = "mesh '" + body->name() +
            "' has a force-controlled motion (its pose depends on the load), which the device "
            "path does not integrate";
  }
#if PSTAC_WITH_CUDA
  if (why.empty() && solver.contributors().size() > static_cast<std::size_t>(cuda::kMaxMeshes))
    why = "more than " + std::to_string(cuda::kMaxMeshes) + " meshes";
#endif
  if (why.empty() && solver.inserting())
    why = "insertion after the start (pour) is not on the device yet";
  if (!why.empty()) {
    if (asked) throw InputError("[simulation] backend = cuda: " + why);
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    // Without a GPU, auto is the CPU and needs no comment; with one, say why it is unused.
    if (verbose && rank == 0 && gpu_present)
      std::printf("pstac: backend auto: running on the CPU (%s)\n", why.c_str());
    return nullptr;
  }
  if (nranks > 1) {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    if (rank == 0)
      std::printf("pstac: backend %s: %d ranks run on the CPU (the GPU path is single-rank "
                  "until its halo exchange is wired to MPI)\n",
                  backend.c_str(), nranks);
    return nullptr;
  }
#if PSTAC_WITH_CUDA
  const int id = cuda::select_device_for_rank(local_rank(comm));
  auto stepper = std::make_unique<CudaStepper>(solver, id);
  if (verbose) std::printf("pstac: backend cuda on %s\n", stepper->device().c_str());
  return stepper;
#else
  return nullptr;
#endif
}

} // namespace pstac::scenarios
