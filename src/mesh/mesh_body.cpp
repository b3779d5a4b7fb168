#include "mesh/mesh_body.hpp"

#include "core/error.hpp"
#include "dem/contact/contact_law.hpp"

namespace pstac::mesh {

MeshBody::MeshBody(std::string name, TriMesh reference, int material,
                   std::unique_ptr<Motion> motion, const dem::MaterialTable& materials, double skin,
                   MPI_Comm comm)
    : name_(std::move(name)), reference_(std::move(reference)), current_(reference_),
      material_(material), motion_(std::move(motion)), materials_(materials), skin_(skin),
      comm_(comm) {
  if (material_ < 0 || material_ >= materials_.count())
    throw InputError("mesh '" + name_ + "': material index out of range");
  // Springs are kept only when a law of a pair with this mesh reads them (as the solver
  // decides for particle pairs): the thesis' slider needs none.
  for (int m = 0; m < materials_.count(); ++m) {
    const dem::PairParams& pp = materials_.pair(m, material_);
    need_history_ = need_history_ || dem::has_tangential_spring(pp.tangential) ||
                    pp.rolling == dem::RollingLaw::ElasticPlastic;
  }
  torque_point_ref_ = motion_->pose().pivot;
  repose();
}

void MeshBody::place_vertices() {
  const Pose& pose = motion_->pose();
  const auto& ref = reference_.vertices();
  moved_.resize(ref.size());
  for (std::size_t v = 0; v < ref.size(); ++v) moved_[v] = pose.apply(ref[v]);
}

void MeshBody::repose() {
  place_vertices();
  current_.move_rigidly(moved_);
  geometry_stale_ = false;
}

void MeshBody::advance(double t, double dt) {
  advance_pose(t, dt);
  sync_geometry();
}

void MeshBody::sync_geometry() {
  if (geometry_stale_) repose();
}

double MeshBody::posed_point_tolerance() {
  if (!geometry_stale_) return current_.point_tolerance();
  place_vertices();
  return TriMesh::point_tolerance_of(moved_);
}

void MeshBody::advance_pose(double t, double dt) {
  retired_ = t >= retire_time_ || t < active_from_;
  Load load;
  if (motion_->needs_load()) {
    // Every rank must move the body identically, so the load is the sum over ranks; the
    // external load (a fluid's) is the same on every rank already.
    double local[6] = {local_force_.x,  local_force_.y,  local_force_.z,
                       local_torque_.x, local_torque_.y, local_torque_.z};
    double sum[6];
    MPI_Allreduce(local, sum, 6, MPI_DOUBLE, MPI_SUM, comm_);
    load.force = Vec3{sum[0], sum[1], sum[2]} + external_.force;
    load.torque = Vec3{sum[3], sum[4], sum[5]} + external_.torque;
    load.point = torque_point();
  }
  motion_->advance(t, dt, load);
  if (motion_->moves()) geometry_stale_ = true;
}

void MeshBody::restart_at(double t, double dt) {
  if (motion_->needs_load())
    throw InputError("mesh '" + name_ +
                     "': a restart cannot restore its force-controlled "
                     "motion (its state is not a function of time); run it from the start");
  retired_ = t >= retire_time_ || t < active_from_;
  // Prescribed motions are functions of time: one advance puts the body at t.
  motion_->advance(t, dt, Load{});
  repose();
  search_.invalidate();
}

void MeshBody::on_rebuild(const dem::ParticleStore& /*p*/) {
  // Indices changed (re-sorted, inserted, removed): the lists are rebuilt at the next
  // add_forces(), which is when the owned set is known. Springs are keyed by gid and stay.
  search_.invalidate();
}

void MeshBody::ensure_lists(const dem::ParticleStore& p, const std::vector<std::int32_t>& owned) {
  if (!search_.built() || search_.particles_moved(p, owned) ||
      (motion_->moves() && search_.mesh_moved(current_)))
    search_.build(current_, p, owned, skin_);
}

const dem::PairParams& MeshBody::pair_for(int m) const {
  const dem::PairParams& pp = materials_.pair(m, material_);
  if (!pp.defined)
    throw InputError("material '" + materials_.materials[m].name + "' touches mesh '" + name_ +
                     "' of material '" + materials_.materials[material_].name +
                     "' but no [contact] section is given for the pair");
  return pp;
}

void MeshBody::add_forces(dem::ParticleStore& P, const std::vector<std::int32_t>& owned,
                          double dt) {
  local_force_ = local_torque_ = {};
  contacts_ = 0;
  if (retired_) return;
  ensure_lists(P, owned);
  if (need_history_) history_.begin_step();
  const RigidVelocity& body = motion_->velocity();
  const Vec3 q = torque_point();
  dem::ContactHistory scratch{};
  for (std::size_t k = 0; k < owned.size(); ++k) {
    const std::int32_t i = owned[k];
    if (P.flags[i] & dem::kFixed) continue;
    const auto cand = search_.candidates(k);
    if (cand.empty()) continue;
    sphere_mesh_contacts(current_, P.x[i], P.radius[i], cand, found_);
    if (found_.empty()) continue;
    const dem::PairParams& pp = pair_for(P.material[i]);
    if (need_history_) history_.springs(P.gid[i], found_, springs_);
    for (std::size_t c = 0; c < found_.size(); ++c) {
      const MeshContact& mc = found_[c];
      const dem::ContactInput in =
          dem::sphere_wall_contact(mc.normal, mc.overlap, P.radius[i], P.mass[i], P.v[i], P.w[i],
                                   body.at(mc.point), body.omega, dt);
      scratch = {};
      dem::ContactHistory& h = need_history_ ? *springs_[c] : scratch;
      const dem::ContactOutput out = dem::contact_force(pp, in, h);
      P.f[i] += out.force;
      P.t[i] += out.torque_t + out.torque_r;
      // The reaction acts at the point the particle's torque_t is taken at (r - δ/2 from its
      // centre), so particle and body together conserve angular momentum exactly; the
      // rolling couple reacts as a pure couple.
      const Vec3 at = P.x[i] - mc.normal * (P.radius[i] - 0.5 * mc.overlap);
      local_force_ -= out.force;
      local_torque_ += cross(at - q, -out.force) - out.torque_r;
      ++contacts_;
      if (wear_params_.coefficient > 0.0) {
        const Vec3 vt = in.v_rel - in.n * dot(in.v_rel, in.n); // sliding over the surface
        if (wear_.empty()) wear_.assign(current_.num_triangles(), 0.0);
        wear_[mc.triangle] += archard_volume(wear_params_, out.normal_force, norm(vt) * dt);
      }
    }
  }
  if (need_history_) history_.end_step();
}

std::vector<double> MeshBody::wear_volume(MPI_Comm comm) const {
  std::vector<double> total(current_.num_triangles(), 0.0);
  if (!wear_.empty()) total = wear_;
  MPI_Allreduce(MPI_IN_PLACE, total.data(), static_cast<int>(total.size()), MPI_DOUBLE, MPI_SUM,
                comm);
  return total;
}

double MeshBody::move_worn_vertices(MPI_Comm comm) {
  const std::vector<double> total = wear_volume(comm);
  wear_applied_.resize(total.size(), 0.0);
  const std::vector<Vec3>& ref = reference_.vertices();
  std::vector<Vec3> moved(ref);
  double largest = 0.0;
  for (int v = 0; v < reference_.num_vertices(); ++v) {
    double volume = 0.0, area = 0.0;
    Vec3 normal{};
    for (const int t : reference_.vertex_triangles(v)) {
      const Tri& tri = reference_.triangle(t);
      const double a = 0.5 * norm(cross(ref[tri[1]] - ref[tri[0]], ref[tri[2]] - ref[tri[0]]));
      volume += total[t] - wear_applied_[t];
      area += a;
      normal += reference_.face_normal(t) * a;
    }
    const double depth = area > 0.0 ? volume / area : 0.0;
    if (!(depth > 0.0) || norm(normal) == 0.0) continue;
    moved[v] = ref[v] - normal * (depth / norm(normal));
    largest = std::max(largest, depth);
  }
  wear_applied_ = total;
  if (largest == 0.0) return 0.0;
  // The reference (and so its normals, edges and tolerance) rebuilt from the moved vertices,
  // then posed where the body is; the triangles' search follows.
  reference_ = TriMesh(std::move(moved), reference_.triangles());
  current_ = reference_;
  repose();
  search_.invalidate();
  return largest;
}

void MeshBody::reduce(MPI_Comm comm) {
  double local[6] = {local_force_.x,  local_force_.y,  local_force_.z,
                     local_torque_.x, local_torque_.y, local_torque_.z};
  double sum[6];
  MPI_Allreduce(local, sum, 6, MPI_DOUBLE, MPI_SUM, comm);
  total_force_ = {sum[0], sum[1], sum[2]};
  total_torque_ = {sum[3], sum[4], sum[5]};
}

} // namespace pstac::mesh
