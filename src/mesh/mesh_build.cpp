// Construction of the [mesh.NAME] bodies: geometry, placement, motion, torque point.
#include "core/error.hpp"
#include "mesh/generators.hpp"
#include "mesh/mesh_setup.hpp"
#include "mesh/motion_force.hpp"
#include "mesh/motion_table.hpp"
#include "mesh/stl_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace pstac::mesh {

namespace {

struct Section {
  const config::Config& cfg;
  std::string name; // "mesh.NAME"

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(cfg.source_file() + ": [" + name + "] " + what);
  }
  double real(const char* k) const { return cfg.real(name, k); }
  Vec3 vec(const char* k) const { return cfg.vec3(name, k); }
  const std::string& str(const char* k) const { return cfg.string(name, k); }
  std::string path(const char* k) const { return cfg.has(name, k) ? cfg.string(name, k) : ""; }
  double positive(const char* k, const std::string& why) const {
    const double v = real(k);
    if (!(v > 0.0)) fail(why + " needs " + k + " > 0");
    return v;
  }
};

// Snapshot files are named after the mesh, so its name must be a plain file-name part.
void check_name(const Section& s, const std::string& mesh) {
  for (char c : mesh)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
      s.fail("the mesh name may hold only letters, digits, '_' and '-'");
}

Mat3 placement_rotation(const Section& s) {
  const double angle = s.real("rotate_angle");
  if (angle == 0.0) return Mat3{};
  return rotation_from_axis_angle(s.vec("rotate_axis"), angle);
}

// Cells along a side of length L for the target edge `res` (0: one cell).
int cells(double length, double res) {
  if (!(res > 0.0)) return 1;
  return std::max(1, static_cast<int>(std::ceil(length / res - 1e-9)));
}

TriMesh generated(const Section& s, const std::string& source) {
  const double res = s.real("resolution");
  if (source == "plate") {
    const Vec3 size = s.vec("size");
    if (!(size.x > 0.0 && size.y > 0.0)) s.fail("source = plate needs size.x > 0 and size.y > 0");
    PlateSpec p;
    p.origin = {-0.5 * size.x, -0.5 * size.y, 0.0};
    p.u = {size.x, 0.0, 0.0};
    p.v = {0.0, size.y, 0.0};
    p.nx = cells(size.x, res);
    p.ny = cells(size.y, res);
    return make_plate(p);
  }
  if (source == "cylinder") {
    CylinderSpec c;
    c.radius = s.positive("radius", "source = cylinder");
    c.height = s.positive("height", "source = cylinder");
    c.n_theta = static_cast<int>(s.cfg.integer(s.name, "segments"));
    c.n_z = cells(c.height, res);
    return make_cylinder_inside(c);
  }
  const Vec3 size = s.vec("size");
  if (!(size.x > 0.0 && size.y > 0.0 && size.z > 0.0))
    s.fail("source = box needs size > 0 on every axis");
  return make_box(size * -0.5, size * 0.5, cells(std::max({size.x, size.y, size.z}), res));
}

TriMesh geometry(const Section& s, bool root) {
  const std::string& source = s.str("source");
  RigidTransform place;
  place.rotation = placement_rotation(s);
  place.translation = s.vec("translate");
  if (source == "file") {
    const std::string file = s.path("file");
    if (file.empty()) s.fail("source = file needs file = PATH.stl");
    const std::string& unit = s.str("unit");
    const double per_unit = unit == "mm" ? 1e-3 : (unit == "um" ? 1e-6 : 1.0);
    place.scale = per_unit * s.real("scale");
    check_transform(place);
    StlReadOptions opt;
    opt.transform = place;
    StlReadResult r = read_stl(file, opt);
    if (root)
      for (const std::string& w : r.warnings)
        std::fprintf(stderr, "pstac: warning: [%s] %s\n", s.name.c_str(), w.c_str());
    return std::move(r.mesh);
  }
  check_transform(place);
  TriMesh m = generated(s, source);
  std::vector<Vec3> placed;
  placed.reserve(m.num_vertices());
  for (const Vec3& v : m.vertices()) placed.push_back(place.apply(v));
  m.move_rigidly(placed);
  return m;
}

std::unique_ptr<Motion> motion(const Section& s, const Vec3& gravity, const Vec3& origin) {
  const std::string& kind = s.str("motion");
  const Vec3 axis = s.vec("axis");
  if (kind == "fixed") return std::make_unique<ConstantMotion>(fixed_motion());
  if (kind == "velocity")
    return std::make_unique<ConstantMotion>(s.vec("velocity"), axis, s.real("omega"), origin);
  if (kind == "helical") {
    const double tip = s.real("tip_speed");
    if (tip == 0.0) s.fail("motion = helical needs tip_speed != 0");
    return std::make_unique<ConstantMotion>(helical_motion(
        tip, s.positive("blade_radius", "motion = helical"), s.real("helix_angle"), axis, origin));
  }
  if (kind == "roller")
    return std::make_unique<ConstantMotion>(
        roller_motion(s.real("roller_speed"), s.vec("direction"), axis, s.real("omega"), origin));
  if (kind == "table") {
    const std::string file = s.path("table_file");
    if (file.empty()) s.fail("motion = table needs table_file = PATH.csv");
    return std::make_unique<TableMotion>(read_motion_table(file), axis, origin);
  }
  ForceMotionSpec f;
  f.axis = unit_axis(axis, "[" + s.name + "] axis");
  f.origin = origin;
  f.applied_force = s.real("applied_force");
  f.mass = s.positive("body_mass", "motion = force");
  f.gravity = gravity;
  f.initial_speed = dot(s.vec("velocity"), f.axis);
  f.omega = s.real("omega");
  f.inertia = s.real("moment_of_inertia");
  f.applied_torque = s.real("applied_torque");
  if (f.inertia == 0.0 && f.applied_torque != 0.0)
    throw InputError(s.cfg.where(s.name, "applied_torque") +
                     ": needs moment_of_inertia > 0 (without it the spin stays omega)");
  return std::make_unique<ForceMotion>(f);
}

} // namespace

std::unique_ptr<Motion> read_motion(const config::Config& cfg, const std::string& section,
                                    const Vec3& gravity, const Vec3& origin) {
  const Section s{cfg, section};
  try {
    return motion(s, gravity, origin);
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.find("[" + section + "]") != std::string::npos) throw;
    s.fail(what);
  }
}

std::vector<int> mesh_materials(const config::Config& cfg, const dem::MaterialTable& materials) {
  std::vector<int> out;
  for (const auto& name : cfg.instances("mesh")) {
    const std::string s = "mesh." + name;
    out.push_back(materials.index(cfg.string(s, "material"), "[" + s + "] material"));
  }
  return out;
}

void build_mesh_bodies(const config::Config& cfg, dem::Solver& solver) {
  int rank = 0;
  MPI_Comm_rank(solver.comm(), &rank);
  const std::vector<int> mats = mesh_materials(cfg, solver.materials());
  const auto names = cfg.instances("mesh");
  for (std::size_t k = 0; k < names.size(); ++k) {
    const Section s{cfg, "mesh." + names[k]};
    check_name(s, names[k]);
    try {
      auto body =
          std::make_unique<MeshBody>(names[k], geometry(s, rank == 0), mats[k],
                                     motion(s, solver.settings().gravity, s.vec("origin")),
                                     solver.materials(), solver.settings().skin, solver.comm());
      // The pivot of every motion is `origin`; a fixed mesh has none, so set it here.
      body->set_torque_point(cfg.has(s.name, "torque_point") ? s.vec("torque_point")
                                                             : s.vec("origin"));
      solver.add_contributor(std::move(body));
    } catch (const CollectiveInputError&) {
      throw;
    } catch (const InputError& e) {
      // Geometry and motion errors do not know the section; say which one it was.
      const std::string what = e.what();
      if (what.find("[" + s.name + "]") != std::string::npos) throw;
      s.fail(what);
    }
  }
}

std::vector<MeshBody*> mesh_bodies(const dem::Solver& solver) {
  std::vector<MeshBody*> out;
  for (const auto& c : solver.contributors())
    if (auto* m = dynamic_cast<MeshBody*>(c.get())) out.push_back(m);
  return out;
}

MeshBody* add_mesh_body(dem::Solver& solver, const std::string& name, TriMesh mesh, int material,
                        std::unique_ptr<Motion> motion) {
  auto body = std::make_unique<MeshBody>(name, std::move(mesh), material, std::move(motion),
                                         solver.materials(), solver.settings().skin, solver.comm());
  MeshBody* raw = body.get();
  solver.add_contributor(std::move(body));
  return raw;
}

} // namespace pstac::mesh
