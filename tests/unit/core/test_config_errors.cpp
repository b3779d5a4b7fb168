// Every class of config error, checked for file:line, section, key and the helpful hint.
#include "config_test_support.hpp"
#include "pstac_catch.hpp"

#include <algorithm>
#include <sstream>

using namespace pstac;
using namespace pstac::config;
using test::contains;
using test::TempDir;

namespace {

// demo_ini with every line that sets a key `extra` sets again (same section) commented out:
// one file sets a key once. Line numbers stay those of demo_ini.
std::string base_without_keys_of(const std::string& extra) {
  // "section|key" of every key line of `text`, in order ("" for other lines).
  auto keys_of = [](const std::string& text) {
    std::vector<std::string> out;
    std::string section;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      const auto eq = line.find('=');
      if (!line.empty() && line[0] == '[') section = line.substr(1, line.find(']') - 1);
      std::string k;
      if (eq != std::string::npos && !line.empty() && line[0] != '#' && line[0] != '[') {
        k = line.substr(0, eq);
        while (!k.empty() && k.back() == ' ') k.pop_back();
        k = section + "|" + k;
      }
      out.push_back(k);
    }
    return out;
  };
  const std::vector<std::string> again = keys_of(extra), base_keys = keys_of(test::demo_ini);
  std::string out;
  std::istringstream base(test::demo_ini);
  std::size_t n = 0;
  for (std::string line; std::getline(base, line); ++n) {
    const std::string& k = base_keys[n];
    const bool twice = !k.empty() && std::find(again.begin(), again.end(), k) != again.end();
    out += (twice ? "# " : "") + line + "\n";
  }
  return out;
}

// Loads demo_ini with `extra` appended and returns the error message.
std::string error_with(const TempDir& dir, const std::string& extra,
                       const std::vector<std::string>& overrides = {}) {
  const auto path = dir.write("run.ini", base_without_keys_of(extra) + extra);
  const std::string msg =
      test::error_of([&] { load_local(path, overrides, test::demo_registry()); });
  INFO(msg);
  CHECK_FALSE(msg.empty());
  return msg;
}

// The line `extra` starts on when appended to demo_ini.
int first_extra_line() {
  int lines = 1;
  for (const char* p = test::demo_ini; *p; ++p) lines += *p == '\n';
  return lines;
}

std::string at(const TempDir& dir, int line_in_extra) {
  return dir.path("run.ini") + ":" + std::to_string(first_extra_line() + line_in_extra) + ": ";
}

} // namespace

TEST_CASE("errors: out of range names the range", "[config]") {
  TempDir dir;
  const auto msg = error_with(dir, "[contact.glass.glass]\nfriction = 1.7\n");
  CHECK(msg == at(dir, 1) + "[contact.glass.glass] friction = 1.7: out of range, expected 0 <= "
                            "friction <= 1");
  const auto m2 = error_with(dir, "[output]\ninterval = 20s\n");
  CHECK(contains(m2, "[output] interval = 20s: out of range (= 20 s), expected 0 s <= interval "
                     "<= 10 s"));
  const auto m3 = error_with(dir, "[simulation]\nsteps = 0\n");
  CHECK(contains(m3, "steps = 0: out of range, expected 1 <= steps <= 1000000"));
}

TEST_CASE("errors: unknown key suggests the closest", "[config]") {
  TempDir dir;
  const auto msg = error_with(dir, "[contact.glass.glass]\nfrction = 0.3\n");
  CHECK(msg ==
        at(dir, 1) + "[contact.glass.glass] unknown key 'frction'; did you mean 'friction'?");
  CHECK(contains(error_with(dir, "[simulation]\ndruation = 1s\n"), "did you mean 'duration'?"));
  CHECK(contains(error_with(dir, "[simulation]\nDuration = 1s\n"), "did you mean 'duration'?"));
  // Far from everything: list the section's keys.
  CHECK(contains(error_with(dir, "[contact.glass.glass]\nzzz = 1\n"),
                 "unknown key 'zzz'; keys of [contact.glass.glass] are: friction, restitution"));
  // A key of another section says where it belongs.
  CHECK(contains(error_with(dir, "[output]\ndensity = 1\n"),
                 "[output] unknown key 'density'; 'density' belongs in [material.NAME]"));
}

TEST_CASE("errors: unknown section suggests the closest", "[config]") {
  TempDir dir;
  CHECK(error_with(dir, "[matrial.wood]\ndensity = 1\n") ==
        at(dir, 0) + "unknown section [matrial.wood]; did you mean [material.wood]?");
  CHECK(contains(error_with(dir, "[simulaton]\n"), "did you mean [simulation]?"));
  CHECK(contains(error_with(dir, "[contact.glass]\n"),
                 "unknown section [contact.glass]: [contact] sections take 2 names after "
                 "'contact.', as in [contact.NAME.NAME]"));
  CHECK(contains(error_with(dir, "[material]\n"), "[material] sections take one name"));
  CHECK(contains(error_with(dir, "[zzzzzzzz]\n"),
                 "unknown section [zzzzzzzz]; scenario 'demo' has sections: run, simulation, "
                 "output, material.NAME, contact.NAME.NAME, mesh.NAME, extra"));
  CHECK(contains(error_with(dir, "", {"simulaton.duration=1s"}),
                 "--set: unknown section [simulaton]; did you mean [simulation]?"));
}

TEST_CASE("errors: wrong types", "[config]") {
  TempDir dir;
  CHECK(error_with(dir, "[simulation]\ntimestep_fraction = abc\n") ==
        at(dir, 1) + "[simulation] timestep_fraction = abc: expected a plain number (no unit), "
                     "got 'abc'");
  CHECK(contains(error_with(dir, "[simulation]\nsteps = 1.5\n"),
                 "[simulation] steps = 1.5: expected an integer, got '1.5'"));
  CHECK(contains(error_with(dir, "[simulation]\nverbose = maybe\n"),
                 "[simulation] verbose = maybe: expected true or false"));
  CHECK(contains(error_with(dir, "[simulation]\nintegrator = eular\n"),
                 "'eular' is not one of: verlet, euler, leapfrog; did you mean 'euler'?"));
  CHECK(contains(error_with(dir, "[simulation]\ngravity = 0, -9.81\n"),
                 "gravity = 0, -9.81: expected three comma-separated components 'x, y, z', got 2"));
  CHECK(contains(error_with(dir, "[simulation]\ngravity = 0, 0, -9.81m\n"),
                 "component z: expected an acceleration (m/s2), got unit 'm'"));
  CHECK(contains(error_with(dir, "[simulation]\nduration =\n"),
                 "[simulation] duration = : empty value, expected a time (s, ms, us)"));
}

TEST_CASE("errors: bad units", "[config]") {
  TempDir dir;
  CHECK(error_with(dir, "[simulation]\nduration = 5kg\n") ==
        at(dir, 1) + "[simulation] duration = 5kg: expected a time (s, ms, us), got unit 'kg'");
  CHECK(contains(error_with(dir, "[material.wood]\ndensity = 700kg/m^3\n"),
                 "unknown unit 'kg/m^3' for a density; use kg/m3"));
}

TEST_CASE("errors: several problems are all reported, one per line", "[config]") {
  TempDir dir;
  const auto msg = error_with(dir, "[simulation]\nsteps = x\nverbose = maybe\n");
  CHECK(contains(msg, "steps = x"));
  CHECK(contains(msg, "\n"));
  CHECK(contains(msg, "verbose = maybe"));
}

TEST_CASE("errors: missing required keys and sections", "[config]") {
  TempDir dir;
  const auto path = dir.write("run.ini", "[run]\nscenario = demo\n[simulation]\nsteps = 3\n"
                                         "[material.wood]\npoisson = 0.2\n");
  const auto msg = test::error_of([&] { load_local(path, {}, test::demo_lookup); });
  CHECK(contains(msg, path + ":3: [simulation] missing required key 'duration' (real, time [s; "
                             "s, ms, us]), e.g. duration = 1s"));
  CHECK(contains(msg, path + ":5: [material.wood] missing required key 'density'"));
  const auto p2 = dir.write("two.ini", "[run]\nscenario = demo\n");
  CHECK(test::error_of([&] { load_local(p2, {}, test::demo_lookup); }) ==
        p2 + ": missing required section [simulation]");
  // A written optional section must have its required keys.
  CHECK(contains(error_with(dir, "[extra]\n"), "[extra] missing required key 'name'"));
}

TEST_CASE("errors: scenario missing or unknown", "[config]") {
  TempDir dir;
  const auto p1 = dir.write("a.ini", "[simulation]\nduration = 1s\n");
  CHECK(test::error_of([&] { load_local(p1, {}, test::demo_registry()); }) ==
        p1 + ": no [run] scenario given; start the file with '[run]' and 'scenario = NAME' "
             "(known scenarios: demo, chute)");
  const auto p2 = dir.write("b.ini", "[run]\nscenario = dmeo\n");
  CHECK(test::error_of([&] { load_local(p2, {}, test::demo_registry()); }) ==
        p2 + ":2: [run] scenario = dmeo: unknown scenario 'dmeo'; did you mean 'demo'? (known "
             "scenarios: demo, chute)");
  const auto p3 = dir.write("c.ini", "[run]\nscenario = xyzzy\n");
  CHECK(test::error_of([&] {
          load_local(p3, {}, test::demo_lookup, {"demo", "chute"});
        }) ==
        p3 + ":2: [run] scenario = xyzzy: unknown scenario 'xyzzy' (known scenarios: demo, chute)");
  CHECK(contains(test::error_of([&] { load_local(p3, {}, test::demo_lookup); }),
                 "unknown scenario 'xyzzy'"));
  // --set can supply the scenario.
  CHECK(load_local(p1, {"run.scenario=demo"}, test::demo_lookup).scenario() == "demo");
}

TEST_CASE("errors: files: missing, empty, missing include, cycle, syntax", "[config]") {
  TempDir dir;
  const std::string missing = dir.path("nope.ini");
  CHECK(test::error_of([&] { load_local(missing, {}, test::demo_lookup); }) ==
        "config file '" + missing + "' not found");

  const auto empty = dir.write("empty.ini", "# only a comment\n\n");
  CHECK(contains(test::error_of([&] { load_local(empty, {}, test::demo_lookup); }),
                 empty + ": file is empty"));

  const auto inc = dir.write("inc.ini", "[run]\nscenario = demo\ninclude = common.ini\n");
  CHECK(test::error_of([&] { load_local(inc, {}, test::demo_lookup); }) ==
        inc + ":3: include file 'common.ini' not found (looked for '" + dir.path("common.ini") +
            "')");

  dir.write("x.ini", "include = y.ini\n");
  dir.write("y.ini", "[simulation]\ninclude = x.ini\n");
  const auto top = dir.write("top.ini", "include = x.ini\n[run]\nscenario = demo\n");
  CHECK(test::error_of([&] { load_local(top, {}, test::demo_lookup); }) ==
        dir.path("y.ini") + ":2: include cycle: " + dir.path("x.ini") + " -> " + dir.path("y.ini") +
            " -> " + dir.path("x.ini"));
  const auto self = dir.write("self.ini", "include = self.ini\n");
  CHECK(contains(test::error_of([&] { load_local(self, {}, test::demo_lookup); }),
                 ":1: include cycle: " + self + " -> " + self));

  const auto bad = dir.write("bad.ini", "[run]\nscenario = demo\nthis is not ini\n");
  CHECK(test::error_of([&] { load_local(bad, {}, test::demo_lookup); }) ==
        bad + ":3: cannot parse 'this is not ini': expected [section], key = value or a # "
              "comment");
  const auto nul = dir.write("nul.ini", std::string("[run]\nscenario = demo\n[simulation]\n"
                                                    "duration = 1s\0003\n",
                                                    51));
  CHECK(test::error_of([&] { load_local(nul, {}, test::demo_lookup); }) ==
        nul + ":4: the line holds a NUL byte");
  const auto twice = dir.write("twice.ini", "[run]\nscenario = demo\nscenario = demo\n");
  CHECK(test::error_of([&] { load_local(twice, {}, test::demo_lookup); }) ==
        twice + ":3: [run] scenario is set twice in this file (first at line 2): which one is "
                "meant?");
  const auto top_key = dir.write("top_key.ini", "duration = 1s\n[run]\nscenario = demo\n");
  CHECK(contains(test::error_of([&] { load_local(top_key, {}, test::demo_lookup); }),
                 top_key + ":1: 'duration = 1s' comes before any [section] header"));
}

TEST_CASE("errors: --set syntax and must_exist paths", "[config]") {
  TempDir dir;
  CHECK(contains(error_with(dir, "", {"duration=1s"}),
                 "--set 'duration=1s': expected section.key=value"));
  CHECK(contains(error_with(dir, "", {"simulation.duration"}), "expected section.key=value"));
  CHECK(error_with(dir, "", {"simulation.duration=1kg"}) ==
        "--set: [simulation] duration = 1kg: expected a time (s, ms, us), got unit 'kg'");
  CHECK(error_with(dir, "[mesh.plate]\nfile = meshes/plate.stl\n") ==
        at(dir, 1) + "[mesh.plate] file = meshes/plate.stl: file not found (looked for '" +
            dir.path("meshes/plate.stl") + "')");
  CHECK(contains(error_with(dir, "[mesh.plate]\n"), "[mesh.plate] missing required key 'file'"));
}
