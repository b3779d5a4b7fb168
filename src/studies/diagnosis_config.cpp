#include "studies/diagnosis_config.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "core/units.hpp"

#include <fmt/format.h>

namespace pstac::studies {

using config::Dim;
using config::Type;

config::Schema make_diagnosis_schema() {
  config::Schema s;
  s.scenario = "diagnose";
  s.help = "Diagnosis: misfit of an avatar against measured data, screening, refit and "
           "held-out selection of catalogue extensions.";
  auto& d = s.section("diagnose");
  d.help = "Settings of the diagnosis (docs/diagnosis.md).";
  d.keys = {
      config::key("refit", Type::String, Dim::None, "",
                  "Avatar parameters refitted with every model: 'KEY LO HI, ...' (units allowed)."),
      config::key("holdout", Type::Real, Dim::None, "0.3",
                  "Fraction of each data set's rows held out of every fit (spread over the range "
                  "of its first condition). 0: nothing held out (too few measurements): the "
                  "candidates are fitted to all points and listed as meeting the data or not, "
                  "and no cause is named.",
                  0.0, 0.8),
      config::key("seed", Type::Integer, Dim::None, "1", "Seed of the held-out split.", 0, 1e18),
      config::key("significance", Type::Real, Dim::None, "0.05",
                  "Level of the misfit, screening and pattern tests.", 1e-6, 0.5),
      config::key("confidence", Type::Real, Dim::None, "0.95",
                  "Confidence of the fitted strength's interval.", 0.5, 0.9999),
      config::key("confounding", Type::Real, Dim::None, "0.95",
                  "|cos| of two signatures above which the candidates are confounded.", 0, 1),
      config::key("gain_sigmas", Type::Real, Dim::None, "2",
                  "Held-out chi2 gain needed, in units of sqrt(2 n_heldout) (the scatter of "
                  "the held-out chi2 of a right model).",
                  0, 10),
      config::key("bic_decisive", Type::Real, Dim::None, "10",
                  "Two accepted candidates that predict the held-out points equally well are "
                  "told apart when one's BIC is lower than the other's by more than this "
                  "(10: 'very strong' on Kass and Raftery's scale); 0: never, they are "
                  "confounded.",
                  0, 1e6),
      config::choice("interval", {"profile", "wald"}, "profile",
                     "Interval of the strength: profile likelihood (refits) or Wald (cheap)."),
      config::key("fd_step", Type::Real, Dim::None, "0.001",
                  "Finite-difference step of the fits, fraction of each range (noisy "
                  "experiments need more).",
                  1e-6, 0.5),
      config::key("max_iterations", Type::Integer, Dim::None, "25",
                  "Levenberg-Marquardt iterations per fit.", 1, 1000),
      config::key("screen_strengths", Type::String, Dim::None,
                  "0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.7, 1",
                  "Screening strengths, as fractions of the way from nesting to the range end."),
      config::key("permutations", Type::Integer, Dim::None, "2000",
                  "Permutations of the pattern tests.", 10, 1e7),
      config::key("probe", Type::String, Dim::None, "",
                  "Extra conditions to probe for a separating measurement: 'KEY LO HI, ...'."),
      config::key("probe_points", Type::Integer, Dim::None, "9", "Probe values per condition.", 2,
                  1000),
      config::key("probe_extend", Type::Real, Dim::None, "0.5",
                  "Probe each measured condition this fraction of its span beyond its range.", 0,
                  10),
      config::key("ranks_per_run", Type::Integer, Dim::None, "1",
                  "MPI ranks per simulation; the others run other simulations at once.", 1, 1e6),
      config::key("resume", Type::Bool, Dim::None, "on",
                  "Reuse the runs logged in runs.tsv by an earlier run of this study."),
      config::key("avatar", Type::String, Dim::None, "extended-avatar.ini",
                  "Extended avatar file to write (relative to the output dir)."),
  };
  auto& data = s.section("data");
  data.family = true;
  data.instance_parts = 1;
  data.required = true;
  data.help = "A measured series and its binding: [data.NAME].";
  data.keys = {
      config::required(config::existing_file("file", "Measured data (docs/measured-data.md).")),
      config::required(
          config::existing_file("config", "Scenario config the avatar runs at these conditions.")),
      config::key("conditions", Type::String, Dim::None, "",
                  "Condition columns and the keys they set: 'COLUMN:section.key, ...'."),
      config::required(config::key("compare", Type::String, Dim::None, "",
                                   "Measured columns and the outputs they are compared with: "
                                   "'COLUMN:output, ...'.")),
      config::key("replicates", Type::Integer, Dim::None, "1",
                  "Simulations per row (chaotic experiments: their scatter enters the residual).",
                  1, 1000),
      config::key("replicate_key", Type::String, Dim::None, "",
                  "Integer key set to 1..replicates (e.g. simulation.seed)."),
  };
  auto& cand = s.section("candidate");
  cand.family = true;
  cand.instance_parts = 1;
  cand.help = "A candidate extension of the catalogue: [candidate.NAME].";
  cand.keys = {
      config::key("help", Type::String, Dim::None, "", "What the extension is, for the report."),
      config::key("switch", Type::String, Dim::None, "",
                  "Overrides that turn it on: 'section.key=value, ...'."),
      config::key("parameter", Type::String, Dim::None, "",
                  "Key its strength sets (empty: a switch without strength); more keys, "
                  "comma-separated, take the same value (e.g. both contact pairs)."),
      config::choice("map", {"identity", "inverse"}, "identity",
                     "The key gets the strength (identity) or 1/strength (inverse)."),
      config::key("range", Type::String, Dim::None, "", "Strength range 'LO, HI' (units allowed)."),
      config::key("nesting", Type::String, Dim::None, "",
                  "Strength at which the candidate is the avatar (required with a parameter)."),
  };
  auto& out = s.section("output");
  out.help = "Study directory: diagnosis.json, diagnosis.md, residuals.csv, runs.tsv, avatar.";
  out.keys = {config::key("dir", Type::String, Dim::None, "results/diagnose", "Directory.")};
  return s;
}

namespace {

std::string where_of(const config::Config& cfg, const std::string& section,
                     const std::string& key) {
  return cfg.where(section, key);
}

// "file:line: [data.NAME]" of a section, from its first key the user wrote.
std::string section_where(const config::Config& cfg, const std::string& section) {
  for (const char* key : {"file", "config", "compare", "conditions"})
    if (cfg.user_set(section, key) && cfg.value(section, key).where.line > 0)
      return fmt::format("{}:{}: [{}]", cfg.value(section, key).where.file,
                         cfg.value(section, key).where.line, section);
  return fmt::format("{}: [{}]", cfg.source_file(), section);
}

double parse_value(const std::string& text, Dim dim, const std::string& where) {
  std::string err;
  const auto v = units::parse(trim_text(text), dim, err);
  if (!v) throw InputError(where + ": '" + text + "': " + err);
  return *v;
}

// "KEY LO HI, ..." -> parameters; every key must exist in every data set's scenario.
std::vector<FitParam> parse_params(const std::string& text, const std::vector<BoundData>& data,
                                   const std::string& where) {
  std::vector<FitParam> out;
  for (const std::string& item : split_list(text)) {
    const auto words = split_list(item, ' ');
    if (words.size() != 3) throw InputError(where + ": '" + item + "' is not 'KEY LO HI'");
    FitParam p;
    p.key = words[0];
    const config::KeySpec* spec = nullptr;
    for (const auto& d : data) spec = &require_key(d.scenario, p.key, where);
    p.lo = parse_value(words[1], spec->dim, where);
    p.hi = parse_value(words[2], spec->dim, where);
    if (!(p.hi > p.lo)) throw InputError(where + ": '" + item + "' needs LO < HI");
    if (p.lo < spec->min || p.hi > spec->max)
      throw InputError(fmt::format("{}: range of '{}' leaves the key's allowed range [{}, {}]",
                                   where, p.key, spec->min, spec->max));
    out.push_back(p);
  }
  return out;
}

Candidate parse_candidate(const config::Config& cfg, const std::string& name,
                          const std::vector<BoundData>& data) {
  const std::string s = "candidate." + name;
  Candidate c;
  c.name = name;
  c.help = cfg.string(s, "help");
  for (const std::string& sw : split_list(cfg.string(s, "switch"))) {
    const auto eq = sw.find('=');
    if (eq == std::string::npos)
      throw InputError(where_of(cfg, s, "switch") + ": '" + sw + "' is not 'section.key=value'");
    for (const auto& d : data)
      require_key(d.scenario, trim_text(sw.substr(0, eq)), where_of(cfg, s, "switch"));
    c.switches.push_back(trim_text(sw.substr(0, eq)) + "=" + trim_text(sw.substr(eq + 1)));
  }
  const std::vector<std::string> params = split_list(cfg.string(s, "parameter"));
  const std::string param = params.empty() ? std::string() : params[0];
  if (param.empty()) {
    if (c.switches.empty())
      throw InputError(where_of(cfg, s, "switch") + ": a candidate needs a switch or a parameter");
    return c;
  }
  c.has_strength = true;
  c.strength.key = param;
  c.strength.inverse = cfg.string(s, "map") == "inverse";
  const config::KeySpec* spec = nullptr;
  for (const auto& d : data) spec = &require_key(d.scenario, param, where_of(cfg, s, "parameter"));
  // Further keys take the same value: the same kind of number as the first.
  for (std::size_t i = 1; i < params.size(); ++i) {
    for (const auto& d : data) {
      const config::KeySpec& k = require_key(d.scenario, params[i], where_of(cfg, s, "parameter"));
      if (k.dim != spec->dim || k.type != spec->type)
        throw InputError(where_of(cfg, s, "parameter") + ": '" + params[i] +
                         "' is not the same kind of value as '" + param + "'");
    }
    c.also_keys.push_back(params[i]);
  }
  const Dim dim = c.strength.inverse ? Dim::None : spec->dim;
  if (c.strength.inverse && spec->dim != Dim::None)
    throw InputError(where_of(cfg, s, "map") + ": map = inverse needs a plain-number key");
  const auto range = split_list(cfg.string(s, "range"));
  if (range.size() != 2)
    throw InputError(where_of(cfg, s, "range") + ": give the strength range as 'LO, HI'");
  c.strength.lo = parse_value(range[0], dim, where_of(cfg, s, "range"));
  c.strength.hi = parse_value(range[1], dim, where_of(cfg, s, "range"));
  if (!(c.strength.hi > c.strength.lo))
    throw InputError(where_of(cfg, s, "range") + ": needs LO < HI");
  if (!cfg.user_set(s, "nesting") || trim_text(cfg.string(s, "nesting")).empty())
    throw InputError(fmt::format("{}: [{}] has a parameter but no nesting value: give the "
                                 "strength at which the candidate is the avatar (e.g. nesting = 0)",
                                 cfg.source_file(), s));
  c.nesting = parse_value(cfg.string(s, "nesting"), dim, where_of(cfg, s, "nesting"));
  if (c.nesting < c.strength.lo || c.nesting > c.strength.hi)
    throw InputError(where_of(cfg, s, "nesting") + ": the nesting value lies outside the range");
  return c;
}

} // namespace

DiagnosisInputs read_diagnosis_inputs(const config::Config& cfg, MPI_Comm comm) {
  DiagnosisInputs in;
  for (const std::string& name : cfg.instances("data")) {
    const std::string s = "data." + name;
    in.data.push_back(bind_data(name, cfg.string(s, "file"), cfg.string(s, "config"),
                                cfg.string(s, "conditions"), cfg.string(s, "compare"),
                                static_cast<int>(cfg.integer(s, "replicates")),
                                cfg.string(s, "replicate_key"), section_where(cfg, s), comm));
  }
  in.phi =
      parse_params(cfg.string("diagnose", "refit"), in.data, where_of(cfg, "diagnose", "refit"));
  in.probe =
      parse_params(cfg.string("diagnose", "probe"), in.data, where_of(cfg, "diagnose", "probe"));
  for (const std::string& name : cfg.instances("candidate"))
    in.cands.push_back(parse_candidate(cfg, name, in.data));
  const std::string at = where_of(cfg, "diagnose", "screen_strengths");
  for (const auto& f : split_list(cfg.string("diagnose", "screen_strengths"))) {
    const double v = parse_value(f, Dim::None, at);
    if (!(v > 0.0 && v <= 1.0))
      throw InputError(at + ": '" + f +
                       "' is not a fraction in (0, 1] of the way from nesting "
                       "to the range end");
    in.fractions.push_back(v);
  }
  if (in.fractions.empty()) throw InputError(at + ": give at least one screening strength");
  in.alpha = cfg.real("diagnose", "significance");
  in.confidence = cfg.real("diagnose", "confidence");
  in.confounding = cfg.real("diagnose", "confounding");
  in.gain_sigmas = cfg.real("diagnose", "gain_sigmas");
  in.bic_decisive = cfg.real("diagnose", "bic_decisive");
  in.holdout = cfg.real("diagnose", "holdout");
  in.interval = cfg.string("diagnose", "interval");
  in.permutations = static_cast<int>(cfg.integer("diagnose", "permutations"));
  in.probe_points = static_cast<int>(cfg.integer("diagnose", "probe_points"));
  in.probe_extend = cfg.real("diagnose", "probe_extend");
  return in;
}

} // namespace pstac::studies
