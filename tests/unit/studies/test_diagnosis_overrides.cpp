// Overrides the diagnosis builds: scaled condition keys and candidates that set several keys.
#include "pstac_catch.hpp"
#include "studies/binding.hpp"
#include "studies/diagnosis_model.hpp"

using namespace pstac::studies;

TEST_CASE("a condition key scaled by a factor gets the factor times the column value") {
  ConditionBinding plain{"d", 0, "insert.pour.diameter"};
  ConditionBinding scaled{"d", 0, "insert.sheet.radius", 10.0};
  CHECK(condition_override(plain, 0.002) == "insert.pour.diameter=0.002");
  CHECK(condition_override(scaled, 0.002) == "insert.sheet.radius=0.02");
}

TEST_CASE("further keys of a candidate take the strength value, and none is set at nesting") {
  Candidate c;
  c.switches = {"contact.a.a.cohesion=pulloff", "contact.a.b.cohesion=pulloff"};
  c.has_strength = true;
  c.strength.key = "contact.a.a.work_of_adhesion";
  c.also_keys = {"contact.a.b.work_of_adhesion"};
  c.nesting = 0.0;
  const auto ov = c.overrides(0.05);
  REQUIRE(ov.size() == 4);
  CHECK(ov[2] == "contact.a.a.work_of_adhesion=0.050000000000000003");
  CHECK(ov[3] == "contact.a.b.work_of_adhesion=0.050000000000000003");
  CHECK(c.overrides(0.0).empty());

  // An inverse map applies to every key alike.
  c.strength.inverse = true;
  const auto inv = c.overrides(4.0);
  CHECK(inv[2] == "contact.a.a.work_of_adhesion=0.25");
  CHECK(inv[3] == "contact.a.b.work_of_adhesion=0.25");
}
