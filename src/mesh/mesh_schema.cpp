// The [mesh.NAME] keys (types, units, defaults, help); read by mesh_build.cpp.
#include "core/config/schema_keys.hpp"
#include "mesh/mesh_setup.hpp"

namespace pstac::mesh {

using config::Dim;
using config::KeySpec;
using config::Type;

using config::choice;
using config::existing_file;
using config::key;

std::vector<KeySpec> motion_keys() {
  return {
      choice("motion", {"fixed", "velocity", "table", "helical", "roller", "force"}, "fixed",
             "fixed; velocity: constant velocity + spin omega about axis through origin; table: "
             "velocities from table_file; helical: rheometer blade (tip_speed, blade_radius, "
             "helix_angle); roller: roller_speed along direction + spin omega; force: pushed "
             "along axis by applied_force against the particles (body_mass)."),
      key("velocity", Type::Vec3, Dim::Velocity, "0, 0, 0",
          "velocity: translation velocity; force: initial velocity (its axial part)."),
      key("omega", Type::Real, Dim::AngularVelocity, "0",
          "velocity, roller, force: spin about axis (right-handed)."),
      key("axis", Type::Vec3, Dim::None, "0, 0, 1",
          "Rotation axis (velocity, table, helical, roller) and travel axis (force)."),
      key("origin", Type::Vec3, Dim::Length, "0, 0, 0",
          "A point on the axis at t = 0; it moves with the body (a fluid [body.NAME]: its centre "
          "unless given)."),
      key("tip_speed", Type::Real, Dim::Velocity, "0",
          "helical: speed of the blade tip along its helix."),
      key("blade_radius", Type::Real, Dim::Length, "0", "helical: blade radius (tip).", 0.0),
      key("helix_angle", Type::Real, Dim::Angle, "-5deg",
          "helical: helix angle; < 0 travels against axis (the FT4 downward test is -5 deg)."),
      existing_file("table_file", "table: CSV 'time, vx, vy, vz, omega' in s, m/s, rad/s."),
      key("roller_speed", Type::Real, Dim::Velocity, "0", "roller: travel speed."),
      key("direction", Type::Vec3, Dim::None, "1, 0, 0", "roller: travel direction."),
      key("applied_force", Type::Real, Dim::Force, "0",
          "force: applied load along axis (negative pushes against axis)."),
      key("body_mass", Type::Real, Dim::Mass, "0", "force: mass of the moving body.", 0.0),
      key("moment_of_inertia", Type::Real, Dim::MomentOfInertia, "0",
          "force: the body's moment of inertia about axis; > 0 frees its spin, driven by "
          "applied_torque against the load's torque from omega on (0: the spin stays omega).",
          0.0),
      key("applied_torque", Type::Real, Dim::Torque, "0",
          "force, moment_of_inertia > 0: drive torque about axis (right-handed)."),
  };
}

void add_mesh_schema(config::Schema& schema) {
  auto& m = schema.section("mesh");
  m.family = true;
  m.help = "Triangle-mesh bodies: [mesh.NAME] from an STL file or a generator, placed, moving "
           "(see docs/meshes.md). Written as snapshots/mesh_NAME_*.h5 with mesh_NAME.xdmf.";
  KeySpec material = key("material", Type::String, Dim::None, "", "Material of the mesh.");
  material.required = true;
  KeySpec torque_point = key("torque_point", Type::Vec3, Dim::Length, "",
                             "Point the torque on the mesh is taken about, at t = 0 (it moves "
                             "with the mesh); default: origin.");
  m.keys = {
      choice("source", {"file", "plate", "cylinder", "box"}, "file",
             "file: an STL (ASCII or binary); plate: size.x × size.y in the xy plane, centred on "
             "the origin, normal +z; cylinder: open, inward normals, axis +z from z = 0 to "
             "height; box: size, centred on the origin, outward normals."),
      existing_file("file", "source = file: the STL, relative to the config file."),
      choice("unit", {"m", "mm", "um"}, "m", "source = file: length unit of the STL's numbers."),
      key("scale", Type::Real, Dim::None, "1",
          "source = file: extra uniform scale factor (after unit).", 0.0),
      key("rotate_axis", Type::Vec3, Dim::None, "0, 0, 1", "Placement: rotation axis."),
      key("rotate_angle", Type::Real, Dim::Angle, "0",
          "Placement: rotation angle (right-handed), applied before translate."),
      key("translate", Type::Vec3, Dim::Length, "0, 0, 0", "Placement: shift, applied last."),
      key("size", Type::Vec3, Dim::Length, "0, 0, 0",
          "plate: x, y extent (z unused); box: x, y, z.", 0.0),
      key("radius", Type::Real, Dim::Length, "0", "cylinder: radius.", 0.0),
      key("height", Type::Real, Dim::Length, "0", "cylinder: height.", 0.0),
      key("segments", Type::Integer, Dim::None, "48", "cylinder: facets around the axis.", 3),
      key("resolution", Type::Real, Dim::Length, "0",
          "Generators: target cell edge (0: one cell per side; cylinder: one ring).", 0.0),
      material,
  };
  for (const KeySpec& k : motion_keys()) m.keys.push_back(k);
  m.keys.push_back(torque_point);
}

} // namespace pstac::mesh
