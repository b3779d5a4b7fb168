#include "coupling/immersed_meshes.hpp"

#include "cfd/grid_loops.hpp"
#include "cfd/immersed_body.hpp"
#include "core/error.hpp"

#include <algorithm>

namespace pstac::coupling {

namespace {

// "bit, blade" or "bit blade": the names in order.
std::vector<std::string> names_in(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : text + ",") {
    if (c == ',' || c == ' ' || c == '\t') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

// The largest cell width at point x (the grid should be uniform around a body).
double width_at(const cfd::FluidGrid& g, const Vec3& x) {
  double h = 0.0;
  for (int a = 0; a < g.dims(); ++a) {
    const int i = std::clamp(g.cell_near(a, cfd::comp(x, a)), 0, g.cells(a) - 1);
    h = std::max(h, g.width(a, i));
  }
  return h;
}

} // namespace

ImmersedMeshes::ImmersedMeshes(const config::Config& cfg, dem::Solver& solver,
                               cfd::FlowSolver& flow) {
  const std::string where = cfg.where("coupling", "immersed");
  std::vector<std::string> available;
  for (const auto& c : solver.contributors())
    if (dynamic_cast<mesh::MeshBody*>(c.get())) available.push_back(c->name());
  std::vector<cfd::ImmersedBody> bodies;
  const double spacing = cfg.real("coupling", "marker_spacing");
  for (const std::string& name : names_in(cfg.string("coupling", "immersed"))) {
    mesh::MeshBody* found = nullptr;
    for (const auto& c : solver.contributors())
      if (c->name() == name) found = dynamic_cast<mesh::MeshBody*>(c.get());
    if (!found) {
      std::string list;
      for (const std::string& a : available) list += (list.empty() ? "" : ", ") + a;
      throw CollectiveInputError(where + ": no mesh '" + name + "' in this run (its meshes: " +
                                 (list.empty() ? "none" : list) + ")");
    }
    if (std::find(meshes_.begin(), meshes_.end(), found) != meshes_.end())
      throw CollectiveInputError(where + ": mesh '" + name + "' is named twice");
    const mesh::TriMesh& ref = found->reference();
    const double h = width_at(flow.layout().grid(), found->torque_point());
    cfd::ImmersedBody b = cfd::surface_body(name, ref.vertices(), ref.triangles(),
                                            found->torque_point_reference(), spacing * h, h);
    b.take_reference();
    b.place_at(found->motion().pose(), found->motion().velocity());
    markers_.push_back(b.markers());
    bodies.push_back(std::move(b));
    meshes_.push_back(found);
  }
  if (!meshes_.empty()) flow.set_bodies(std::move(bodies));
}

void ImmersedMeshes::before_fluid_step(cfd::FlowSolver& flow) const {
  for (std::size_t k = 0; k < meshes_.size(); ++k)
    flow.body(k).place_at(meshes_[k]->motion().pose(), meshes_[k]->motion().velocity());
}

void ImmersedMeshes::after_fluid_step(const cfd::FlowSolver& flow, double density) {
  for (std::size_t k = 0; k < meshes_.size(); ++k) {
    const cfd::BodyLoad& l = flow.body_loads()[k];
    meshes_[k]->set_external_load(l.force * density, l.torque * density);
  }
}

} // namespace pstac::coupling
