#include "core/error.hpp"
#include "io/csv_read.hpp"
#include "io_test_support.hpp"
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

TEST_CASE("csv_read splits blank-line blocks and skips comments", "[io][csv]") {
  const auto d = io::parse_numeric_text("# reference data, Hertz contact\n"
                                        "0 1.5   # first\n"
                                        "1\t2.5\n"
                                        "# a comment line does not end the block\n"
                                        "2 +3.5e-1\n"
                                        "\n"
                                        "\n"
                                        "10 -1\r\n"
                                        "11 -2",
                                        "ref.dat");
  REQUIRE(d.blocks.size() == 2);
  CHECK(d.header.empty());
  CHECK(d.blocks[0].first_line == 2);
  CHECK(d.blocks[0].rows == std::vector<std::vector<double>>{{0, 1.5}, {1, 2.5}, {2, 0.35}});
  CHECK(d.blocks[1].first_line == 8);
  CHECK(d.blocks[1].rows == std::vector<std::vector<double>>{{10, -1}, {11, -2}});
}

TEST_CASE("csv_read reads comma separated values with a header", "[io][csv]") {
  const auto d =
      io::parse_numeric_text("time [s], e [J]\n0, 1\n1 ,2\n3,nan\n", "t.csv", {.header = true});
  CHECK(d.header == std::vector<std::string>{"time [s]", "e [J]"});
  REQUIRE(d.blocks.size() == 1);
  REQUIRE(d.blocks[0].rows.size() == 3);
  CHECK(d.blocks[0].rows[1] == std::vector<double>{1, 2});
  CHECK(std::isnan(d.blocks[0].rows[2][1]));
}

TEST_CASE("csv_read refuses nan and inf in input tables (finite_only)", "[io][csv]") {
  for (const char* bad : {"nan", "inf", "-inf"})
    CHECK_THROWS_WITH(io::parse_numeric_text(std::string("a [s], b [m]\n0, 1\n1, ") + bad + "\n",
                                             "in.csv", {.header = true, .finite_only = true}),
                      ContainsSubstring("in.csv:3:") && ContainsSubstring("not a finite number"));
}

TEST_CASE("csv_read of empty or comment-only text gives no blocks", "[io][csv]") {
  CHECK(io::parse_numeric_text("", "e").blocks.empty());
  CHECK(io::parse_numeric_text("# nothing\n\n  \n", "e").blocks.empty());
}

TEST_CASE("csv_read errors name file and line", "[io][csv]") {
  CHECK_THROWS_WITH(io::parse_numeric_text("1 2\n3 x\n", "a.dat"),
                    ContainsSubstring("a.dat:2:") && ContainsSubstring("'x' is not a number"));
  CHECK_THROWS_WITH(io::parse_numeric_text("1 2\n3\n", "a.dat"),
                    ContainsSubstring("a.dat:2: expected 2 values, found 1"));
  CHECK_THROWS_WITH(io::parse_numeric_text("# c\n1,,2\n", "b.csv"),
                    ContainsSubstring("b.csv:2: empty field"));
  CHECK_THROWS_WITH(io::parse_numeric_text("a,b\n1,2,3\n", "h.csv", {.header = true}),
                    ContainsSubstring("h.csv:2: expected 2 values, found 3"));
  CHECK_THROWS_WITH(io::parse_numeric_text("1.5.2\n", "c.dat"), ContainsSubstring("c.dat:1:"));
  CHECK_THROWS_AS(io::parse_numeric_text("1 2\n3\n", "a.dat"), InputError);
}

TEST_CASE("csv_read reads a file and names a missing one", "[io][csv]") {
  const auto dir = io_test::scratch_dir("csv_read_file");
  std::ofstream(dir / "r.dat") << "1 2\n3 4\n\n5 6\n";
  const auto d = io::read_numeric_file(dir / "r.dat");
  CHECK(d.blocks.size() == 2);
  CHECK_THROWS_WITH(io::read_numeric_file(dir / "none.dat"),
                    ContainsSubstring((dir / "none.dat").string()));
}
