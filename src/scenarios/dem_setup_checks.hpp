// Checks of a DEM set-up before any particle is made: each [insert.NAME] inside the domain and in
// front of every plane wall with a count a run can hold; a contact law for every pair that can
// meet.
#pragma once

#include "core/config/config.hpp"
#include "dem/domain.hpp"
#include "dem/insertion.hpp"
#include "dem/materials.hpp"
#include "dem/walls.hpp"

#include <vector>

namespace pstac::scenarios {

// Most particles one insertion may make (a lattice that fills its region is estimated first).
inline constexpr double kMaxInsertedParticles = 1e9;

// Throws InputError naming the section and keys when the insertion cannot work.
void check_insert_fits(const config::Config& cfg, const dem::InsertSpec& spec,
                       const dem::Domain& domain, const std::vector<dem::Wall>& walls);

// Throws InputError naming the missing [contact.A.B] section when an inserted material has no
// law with another inserted material, a wall's or a body's (mesh or scenario-built) material.
void check_contact_pairs(const config::Config& cfg, const std::vector<dem::InsertSpec>& specs,
                         const std::vector<dem::Wall>& walls,
                         const std::vector<int>& body_materials, const dem::MaterialTable& mats);

} // namespace pstac::scenarios
