#include "core/error.hpp"
#include "io/measured_data.hpp"
#include "pstac_catch.hpp"

#include <cmath>

using namespace pstac;
#if PSTAC_CATCH2_MAJOR >= 3
using Catch::Matchers::ContainsSubstring;
#else
static auto ContainsSubstring(const std::string& s) {
  return Catch::Matchers::Contains(s);
}
#endif

namespace {
const char* kGood = "# pstac measured data v1\n"
                    "# experiment: ft4_downward\n"
                    "# source: bench log 2026-01-01\n"
                    "# replicates: 5\n"
                    "# condition tip_speed: 100 mm/s\n"
                    "# condition fill_height: 14mm\n"
                    "# free text: a note, kept as metadata too\n"
                    "height [mm], cumulative_energy [mJ], cumulative_energy_u [mJ]\n"
                    "10, 0, 0\n"
                    "5, 12.5, 1.5\n"
                    "0, 30, 2\n";
} // namespace

TEST_CASE("measured data: metadata, conditions and columns come back in SI", "[io][measured]") {
  const io::MeasuredData d = io::parse_measured_data(kGood, "e.csv");
  CHECK(d.experiment == "ft4_downward");
  CHECK(d.replicates == 5);
  CHECK(d.meta.at("source") == "bench log 2026-01-01");
  CHECK(d.condition("tip_speed") == Approx(0.1));
  CHECK(d.condition_units.at("tip_speed") == "m/s");
  CHECK(d.condition("fill_height") == Approx(0.014));
  REQUIRE(d.columns.size() == 3);
  CHECK(d.columns[1].unit == "mJ");
  CHECK(d.columns[1].si_unit == "J");
  const auto h = d.column("height");
  CHECK(h == std::vector<double>{0.010, 0.005, 0.0});
  const auto e = d.column("cumulative_energy");
  CHECK(e[1] == Approx(0.0125));
  const auto u = d.uncertainty("cumulative_energy");
  REQUIRE(u.size() == 3);
  CHECK(u[2] == Approx(0.002));
  CHECK(d.uncertainty("height").empty());
  CHECK_THROWS_WITH(d.column("torque"), ContainsSubstring("no column 'torque'"));
  CHECK_THROWS_WITH(d.condition("vessel"), ContainsSubstring("no condition 'vessel'"));
}

TEST_CASE("measured data: broken files name the problem", "[io][measured]") {
  const std::string head = "# pstac measured data v1\n# experiment: repose_angle\n"
                           "# source: s\n# replicates: 3\n";
  CHECK_THROWS_WITH(io::parse_measured_data("# experiment: x\na [m]\n1\n", "f.csv"),
                    ContainsSubstring("not a measured-data file"));
  CHECK_THROWS_WITH(io::parse_measured_data("# pstac measured data v1\n# experiment: x\n"
                                            "# source: s\na [m]\n1\n",
                                            "f.csv"),
                    ContainsSubstring("'# replicates: ...' missing"));
  CHECK_THROWS_WITH(io::parse_measured_data(head + "angle\n21\n", "f.csv"),
                    ContainsSubstring("has no unit"));
  CHECK_THROWS_WITH(io::parse_measured_data(head + "angle [furlong]\n21\n", "f.csv"),
                    ContainsSubstring("f.csv:5: column 'angle': unknown unit 'furlong'"));
  CHECK_THROWS_WITH(io::parse_measured_data(head + "angle [deg], spread_u [deg]\n21, 1\n", "f.csv"),
                    ContainsSubstring("has no column 'spread'"));
  CHECK_THROWS_WITH(io::parse_measured_data(head + "angle [deg], angle_u [mm]\n21, 1\n", "f.csv"),
                    ContainsSubstring("is in mm but 'angle' is in deg"));
  CHECK_THROWS_WITH(io::parse_measured_data(head + "angle [deg]\n", "f.csv"),
                    ContainsSubstring("no data rows"));
  CHECK_THROWS_WITH(io::parse_measured_data("# pstac measured data v1\n# experiment: x\n"
                                            "# source: s\n# replicates: many\na [m]\n1\n",
                                            "f.csv"),
                    ContainsSubstring("f.csv:4: replicates must be a whole number"));
  CHECK_THROWS_WITH(io::parse_measured_data(head + "# condition speed: fast\na [m]\n1\n", "f.csv"),
                    ContainsSubstring("does not start with a number"));
  const io::MeasuredData d =
      io::parse_measured_data(head + "angle [deg], angle_u [deg]\n21.5, 0.5\n", "f.csv");
  CHECK(d.column("angle")[0] == Approx(21.5 * M_PI / 180.0));
}

TEST_CASE("measured data: a column of the wrong kind and non-finite values are refused",
          "[io][measured]") {
  const io::MeasuredData d = io::parse_measured_data(kGood, "e.csv");
  CHECK(d.column("cumulative_energy", "J").at(1) == Approx(0.0125));
  std::string newtons = kGood;
  newtons.replace(newtons.find("cumulative_energy [mJ], cumulative_energy_u [mJ]"), 48,
                  "cumulative_energy [N], cumulative_energy_u [N]");
  const io::MeasuredData n = io::parse_measured_data(newtons, "n.csv");
  CHECK_THROWS_WITH(n.column("cumulative_energy", "J"),
                    ContainsSubstring("n.csv") &&
                        ContainsSubstring("'cumulative_energy' is in N") &&
                        ContainsSubstring("expected a unit of J"));
  for (const char* bad : {"nan", "inf", "-inf"}) {
    std::string text = kGood;
    text.replace(text.find("5, 12.5, 1.5"), 12, std::string("5, ") + bad + ", 1.5");
    CHECK_THROWS_WITH(io::parse_measured_data(text, "b.csv"),
                      ContainsSubstring("b.csv:10") && ContainsSubstring("not a finite number"));
  }
}
