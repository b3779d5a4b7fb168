// CPU vs GPU with moving triangle meshes, through the production path (select_backend's
// CudaStepper on a dem::Solver holding MeshBody contributors). Two cases, 3000 steps each,
// compared every 500 steps by gid:
//  A. slider, rotation off: ~700 spheres on a fixed, randomly triangulated plate, stirred by
//     a box paddle turning about z at 10 rad/s (ConstantMotion);
//  B. tangential history, rotation on: ~500 spheres in a faceted cylinder vessel on a plate,
//     the 23.5 mm FT4 impeller descending along a helix into them (ProgramMotion: at rest,
//     then 0.17 m/s down and 84 rad/s), so contacts slide across faces, edges and vertices
//     and the springs carry over between features.
// Compared: particle positions and velocities, and each mesh's force and torque of the last
// step (MeshBody::local_force()/local_torque(), what the scenarios' output reads).
//
// Tolerance (as test_device_agreement.cpp, which explains it): the GPU contracts FMAs and sums
// the mesh load in another order, so the two paths differ by round-off that a colliding bed
// amplifies. The yardstick is a second CPU run from positions perturbed by 1e-11 d. At every
// checkpoint where that run is within 1e-3 d of the first, the GPU must be at least as close
// to the CPU in positions, velocities and each mesh's force and torque (relative, with a
// floor of 1e-12): the 1e-11 d perturbation moves each contact's load by about 1e-8 of it,
// far above the summation-order round-off of a sum of contacts. At least two checkpoints
// per case must be compared. Exits 77 when no GPU is visible.
#include "dem/gather.hpp"
#include "dem/solver.hpp"
#include "device_info.hpp"
#include "gpu_bed.hpp"
#include "mesh/generators.hpp"
#include "mesh/generators_ft4.hpp"
#include "mesh/mesh_body.hpp"
#include "mesh/mesh_contacts.hpp"
#include "mesh/motion_program.hpp"
#include "scenarios/dem_device.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <mpi.h>
#include <string>

using namespace pstac;

namespace {

constexpr double d = 2e-3;

using gputest::Deviation;

double rel(const Vec3& ref, const Vec3& x) {
  const double diff = norm(ref - x);
  return diff == 0.0 ? 0.0 : diff / std::max(norm(ref), 1e-300);
}

// Material 0 "glass" (particles), 1 "steel" (meshes); every pair the same linear law.
dem::MaterialTable two_materials(dem::TangentialLaw tangential) {
  dem::MaterialTable t = gputest::one_material(tangential, 2000.0, 0.4);
  t.materials.push_back({"steel", 7800.0, 0.0, 0.3});
  const dem::PairParams p = t.pairs[0];
  t.pairs.assign(4, p);
  return t;
}

struct MeshSpec {
  std::string name;
  std::function<mesh::TriMesh()> geometry;
  std::function<std::unique_ptr<mesh::Motion>()> motion;
};

struct Case {
  const char* name;
  dem::Domain domain;
  dem::MaterialTable materials;
  dem::SolverSettings settings;
  dem::ParticleStore particles;
  std::vector<MeshSpec> meshes;
};

std::unique_ptr<dem::Solver> make_solver(const Case& c, const dem::ParticleStore& p) {
  auto s = std::make_unique<dem::Solver>(MPI_COMM_SELF, c.domain, c.materials,
                                         std::vector<dem::Wall>{}, c.settings);
  for (const MeshSpec& m : c.meshes)
    s->add_contributor(std::make_unique<mesh::MeshBody>(
        m.name, m.geometry(), 1, m.motion(), c.materials, c.settings.skin, MPI_COMM_SELF));
  s->particles = p;
  return s;
}

// Drops the spheres of `p` that touch (with 10 % margin) a mesh of the case at t = 0.
dem::ParticleStore clear_of_meshes(const Case& c, const dem::ParticleStore& p) {
  std::vector<mesh::TriMesh> meshes;
  for (const MeshSpec& m : c.meshes) {
    mesh::MeshBody b(m.name, m.geometry(), 1, m.motion(), c.materials, 0.0, MPI_COMM_SELF);
    meshes.push_back(b.mesh());
  }
  dem::ParticleStore out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    bool touches = false;
    for (const mesh::TriMesh& m : meshes) {
      std::vector<int> all(m.num_triangles());
      for (int t = 0; t < m.num_triangles(); ++t) all[t] = t;
      touches = touches || !mesh::sphere_mesh_contacts(m, p.x[i], 1.1 * p.radius[i], all).empty();
    }
    if (touches) continue;
    const std::size_t a = out.add(p.gid[i], p.x[i], p.radius[i], 2500.0, p.material[i]);
    out.v[a] = p.v[i];
  }
  return out;
}

std::vector<mesh::MeshBody*> bodies(const dem::Solver& s) {
  std::vector<mesh::MeshBody*> out;
  for (const auto& c : s.contributors()) out.push_back(dynamic_cast<mesh::MeshBody*>(c.get()));
  return out;
}

bool run_case(const Case& c) {
  const int segments = 6, seg_steps = 500;
  auto cpu = make_solver(c, c.particles);
  dem::ParticleStore perturbed = c.particles;
  gputest::perturb_positions(perturbed.x, d);
  auto ref = make_solver(c, perturbed);
  auto gsolver = make_solver(c, c.particles);
  // The first forces on the host, as a run's first step would compute them (and the owned
  // set, as run_dem has it before select_backend): the stepper keeps them.
  gsolver->prepare_forces();
  std::unique_ptr<scenarios::DeviceStepper> gpu =
      scenarios::select_backend("cuda", *gsolver, MPI_COMM_SELF, false);
  const auto bc = bodies(*cpu), br = bodies(*ref), bg = bodies(*gsolver);

  bool ok = true;
  int compared = 0;
  for (int s = 1; s <= segments; ++s) {
    for (int k = 0; k < seg_steps; ++k) cpu->step(), ref->step();
    gpu->step(seg_steps);
    const dem::ParticleStore mine = dem::owned_particles(*cpu);
    const Deviation dg = gputest::compare(mine, gpu->particles(), d, cpu->domain());
    const Deviation dr = gputest::compare(mine, dem::owned_particles(*ref), d, cpu->domain());
    const bool linear = dr.x < 1e-3;
    bool pass = dg.same_particles && (!linear || (dg.x <= dr.x && dg.v <= dr.v));
    std::printf("  %s, %d steps: max |dx|/d = %.3e (perturbed cpu %.3e), max |dv|/vmax = %.3e "
                "(%.3e); particles %zu/%zu, gpu t = %.9g cpu t = %.9g\n",
                c.name, s * seg_steps, dg.x, dr.x, dg.v, dr.v, gpu->particles().size(), mine.size(),
                gsolver->time, cpu->time);
    for (std::size_t m = 0; m < bc.size(); ++m) {
      const double fg = rel(bc[m]->local_force(), bg[m]->local_force());
      const double fr = rel(bc[m]->local_force(), br[m]->local_force());
      const double tg = rel(bc[m]->local_torque(), bg[m]->local_torque());
      const double tr = rel(bc[m]->local_torque(), br[m]->local_torque());
      const bool load_ok = fg <= std::max(fr, 1e-12) && tg <= std::max(tr, 1e-12);
      if (linear) pass = pass && load_ok;
      const Vec3 f = bc[m]->local_force(), t = bc[m]->local_torque();
      std::printf("    mesh %s: cpu F = (%.6e %.6e %.6e) N, T = (%.6e %.6e %.6e) N m, %zu "
                  "contacts (gpu %zu); rel. diff gpu F %.3e (perturbed %.3e), T %.3e (%.3e)%s\n",
                  bc[m]->name().c_str(), f.x, f.y, f.z, t.x, t.y, t.z, bc[m]->contact_count(),
                  bg[m]->contact_count(), fg, fr, tg, tr, load_ok ? "" : "  <- outside");
    }
    const char* verdict =
        !dg.same_particles ? "FAIL" : (linear ? (pass ? "PASS" : "FAIL") : "INFO");
    if (linear) ++compared;
    if (!pass) ok = false;
    std::printf("%s  cpu-vs-gpu meshes %s, %d steps%s\n", verdict, c.name, s * seg_steps,
                linear ? "" : " [not compared: round-off has grown to the motion's size]");
  }
  const std::string what = std::string("cpu-vs-gpu meshes ") + c.name;
  return gputest::enough_checkpoints(what.c_str(), compared) && ok;
}

Case paddle_case() {
  Case c{"A: slider, rotation off, plate + turning paddle", {}, {}, {}, {}, {}};
  c.domain.lo = {-12 * d, -12 * d, -3 * d};
  c.domain.hi = {12 * d, 12 * d, 20 * d};
  c.materials = two_materials(dem::TangentialLaw::Slider);
  c.settings.dt = 1e-5;
  c.settings.rotation = false;
  c.settings.skin = 0.2 * 1.1 * d;
  c.meshes.push_back({"floor",
                      [] {
                        mesh::PlateSpec p;
                        p.origin = {-10 * d, -10 * d, 0.0};
                        p.u = {20 * d, 0, 0};
                        p.v = {0, 20 * d, 0};
                        p.nx = p.ny = 8;
                        p.random_diagonals = true;
                        p.seed = 7;
                        return mesh::make_plate(p);
                      },
                      [] { return std::make_unique<mesh::ConstantMotion>(mesh::fixed_motion()); }});
  c.meshes.push_back(
      {"paddle",
       [] {
         return mesh::make_box({-6 * d, -0.75 * d, 0.3 * d}, {6 * d, 0.75 * d, 3 * d}, 2);
       },
       [] {
         return std::make_unique<mesh::ConstantMotion>(Vec3{}, Vec3{0, 0, 1}, 10.0, Vec3{},
                                                       "velocity");
       }});
  dem::ParticleStore p = gputest::jittered_lattice(12, 12, 6, d, 0.15 * d, 0.05, 21);
  for (Vec3& x : p.x) x.x -= 6 * 1.1 * d, x.y -= 6 * 1.1 * d;
  c.particles = clear_of_meshes(c, p);
  return c;
}

Case blade_case() {
  Case c{"B: history, rotation on, FT4 blade into a vessel", {}, {}, {}, {}, {}};
  const double R = 12.5e-3;
  c.domain.lo = {-R - 2 * d, -R - 2 * d, -3 * d};
  c.domain.hi = {R + 2 * d, R + 2 * d, 60e-3};
  c.materials = two_materials(dem::TangentialLaw::History);
  c.settings.dt = 1e-5;
  c.settings.rotation = true;
  c.settings.skin = 0.2 * 1.1 * d;
  c.meshes.push_back({"floor",
                      [R] {
                        mesh::PlateSpec p;
                        p.origin = {-R - d, -R - d, 0.0};
                        p.u = {2 * R + 2 * d, 0, 0};
                        p.v = {0, 2 * R + 2 * d, 0};
                        p.nx = p.ny = 6;
                        return mesh::make_plate(p);
                      },
                      [] { return std::make_unique<mesh::ConstantMotion>(mesh::fixed_motion()); }});
  c.meshes.push_back({"vessel",
                      [R] {
                        mesh::CylinderSpec s;
                        s.radius = R;
                        s.height = 55e-3;
                        s.n_theta = 32;
                        s.n_z = 3;
                        return mesh::make_cylinder_inside(s);
                      },
                      [] { return std::make_unique<mesh::ConstantMotion>(mesh::fixed_motion()); }});
  const double bed_top = 6 * 1.1 * d + 0.15 * d;
  mesh::Ft4ImpellerSpec bs = mesh::ft4_impeller_23_5mm();
  bs.center = {0.0, 0.0, bed_top - 0.25 * bs.blade_height};
  c.meshes.push_back({"blade", [bs] { return mesh::make_ft4_impeller(bs); },
                      [bs] {
                        auto m = std::make_unique<mesh::ProgramMotion>(Vec3{0, 0, 1}, bs.center);
                        m->append({0.002, 1.0, -0.17, 84.0});
                        return m;
                      }});
  dem::ParticleStore lattice = gputest::jittered_lattice(12, 12, 6, d, 0.15 * d, 0.05, 22);
  dem::ParticleStore p;
  for (std::size_t i = 0; i < lattice.size(); ++i) {
    Vec3 x = lattice.x[i] - Vec3{6 * 1.1 * d, 6 * 1.1 * d, 0.0};
    if (std::hypot(x.x, x.y) > R - 0.7 * d) continue;
    const std::size_t a = p.add(lattice.gid[i], x, lattice.radius[i], 2500.0, 0);
    p.v[a] = lattice.v[i];
  }
  c.particles = clear_of_meshes(c, p);
  return c;
}

} // namespace

int main(int argc, char** argv) {
  return gputest::gpu_test_main(argc, argv, [] {
    bool ok = true;
    for (const Case& c : {paddle_case(), blade_case()}) {
      std::printf("%s: %zu particles\n", c.name, c.particles.size());
      ok = run_case(c) && ok;
    }
    return ok;
  });
}
