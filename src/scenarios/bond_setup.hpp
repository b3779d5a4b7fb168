// The [bonds] section of every particle scenario: when and how the grains are bonded
// (eqs. 10.1-10.4), the BondSet it adds to the solver, and the bonding step in the time loop.
#pragma once

#include "core/config/config.hpp"
#include "core/config/schema.hpp"
#include "dem/bonds.hpp"
#include "dem/solver.hpp"

#include <string>

namespace pstac::scenarios {

void add_bond_schema(config::Schema& schema);

struct BondSchedule {
  dem::BondSet* set = nullptr; // owned by the solver; null without [bonds]
  double time = 0.0;           // bond at the end of the first step reaching it
  double distance_ratio = 1.1;
  bool pending = false; // not yet bonded in this run
};

// Adds the BondSet to the solver when [bonds] enabled. Throws InputError naming the key for a
// bonding reach beyond the neighbour cut-off, and for the GPU on several ranks or the
// decomposed GPU path (bonds run on the device on one rank only so far).
BondSchedule build_bonds(const config::Config& cfg, dem::Solver& solver, std::string& backend);

// After a step: bonds the grains if this step reached the bonding time (collective; prints the
// count on rank 0 unless quiet). A run restarted after the bonding time has its bonds from the
// checkpoint and bonds nothing.
void bond_if_due(BondSchedule& s, dem::Solver& solver, bool print);

// Which of the next n steps (1..n) reaches the bonding time (bond_if_due() bonds after it),
// or 0 when none does or nothing is pending.
long steps_to_bonding(const BondSchedule& s, const dem::Solver& solver, long n);

// The solver's BondSet, or null.
dem::BondSet* bond_set(const dem::Solver& solver);

} // namespace pstac::scenarios
