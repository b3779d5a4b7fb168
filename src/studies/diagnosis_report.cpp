#include "studies/diagnosis_report.hpp"

#include "core/error.hpp"
#include "io/atomic_file.hpp"

#include <fmt/format.h>

namespace pstac::studies {

namespace {

using nlohmann::json;

std::string num(const json& v);

std::string num(const json& v) {
  if (v.is_number()) return fmt::format("{:.4g}", v.get<double>());
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "–";
  if (v.is_array()) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + num(x);
    return "[" + s + "]";
  }
  return v.dump();
}

std::string get(const json& j, const char* key) {
  return j.contains(key) ? num(j.at(key)) : "–";
}

} // namespace

std::string diagnosis_markdown(const json& doc) {
  std::string md = "# Diagnosis\n\n";
  md += "**Answer: " + doc.value("summary", std::string("(none)")) + "**\n\n";
  md += "## Data\n\n| data | scenario | rows | compared | conditions | replicates | source |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& d : doc.value("data", json::array())) {
    std::string cmp, cond;
    for (const auto& c : d["compare"])
      cmp += (cmp.empty() ? "" : ", ") + c["column"].get<std::string>() + " → " +
             c["output"].get<std::string>();
    for (const auto& c : d["conditions"]) {
      const double f = c.value("factor", 1.0);
      cond += (cond.empty() ? "" : ", ") + c["column"].get<std::string>() + " → " +
              c["key"].get<std::string>() + (f != 1.0 ? fmt::format(" × {:.4g}", f) : "");
    }
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", num(d["name"]), num(d["scenario"]),
                      num(d["rows"]), cmp, cond, num(d["replicates"]), num(d["source"]));
  }
  if (doc.contains("points"))
    md += fmt::format("\n{} points: {} for the fits, {} held out of every fit and used only to "
                      "judge.\n",
                      num(doc["points"]["total"]), num(doc["points"]["training"]),
                      num(doc["points"]["held_out"]));
  if (doc.contains("misfit")) {
    const json& m = doc["misfit"];
    md += "\n## Misfit of the avatar\n\n";
    md += fmt::format("- As given: chi2 = {} ({} per point, p = {}).\n",
                      get(m["avatar_as_given"], "chi2"), get(m["avatar_as_given"], "chi2_per_dof"),
                      get(m["avatar_as_given"], "p_value"));
    md += "- Own parameters refitted on the training points:";
    if (m["refit"].empty()) md += " none (`[diagnose] refit` is empty)";
    for (const auto& [k, v] : m["refit"].items()) md += " " + k + " = " + num(v);
    md += fmt::format("\n- chi2 = {} on {} degrees of freedom, chi2/dof = {}, p = {}: **{}**.\n",
                      get(m, "chi2"), get(m, "dof"), get(m, "chi2_per_dof"), get(m, "p_value"),
                      m.value("significant", false) ? "a significant misfit"
                                                    : "consistent with the noise");
    md += "\nPattern of the standardised residuals against each condition (Spearman rank "
          "correlation of the residual and of its magnitude, permutation p-values; "
          "significant after Bonferroni over all tests):\n\n"
          "| data | column | condition | trend | p | magnitude | p | max abs residual | at | "
          "beyond 2 sigma | significant |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& p : m.value("patterns", json::array()))
      md += fmt::format(
          "| {} | {} | {} | {} | {} | {} | {} | {} | {} {} | {} | {} |\n", num(p["data"]),
          num(p["column"]), num(p["condition"]), get(p, "trend_correlation"), get(p, "trend_p"),
          get(p, "magnitude_correlation"), get(p, "magnitude_p"), get(p, "max_abs_residual"),
          get(p, "at_condition"), num(p["condition_unit_si"]),
          p.contains("beyond_2_sigma") ? num(p["beyond_2_sigma"]) : "none", get(p, "significant"));
  }
  md += "\n## Candidates\n\n| candidate | screening gain (threshold) | survived | strength | "
        "interval "
        "| held-out chi2 gain (its sd) | BIC (avatar) | held-out | BIC | excludes nesting | "
        "accepted |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : doc.value("candidates", json::array())) {
    const json& s = c["screen"];
    const json f = c.value("fit", json::object());
    const json cr = c.value("criteria", json::object());
    md += fmt::format(
        "| {} | {} ({}) | {} | {} | {} | {} ({}) | {} ({}) | {} | {} | {} | **{}** |\n",
        num(c["name"]), get(s, "gain"), get(s, "threshold"), get(s, "survived"), get(f, "strength"),
        get(f, "interval"), get(f, "heldout_chi2_gain"), get(f, "heldout_chi2_sd"), get(f, "bic"),
        get(f, "bic_avatar"), get(cr, "heldout_gain"), get(cr, "bic"),
        get(cr, "interval_excludes_nesting"), get(c, "accepted"));
  }
  md += "\n";
  for (const auto& c : doc.value("candidates", json::array())) {
    md +=
        "- **" + num(c["name"]) + "**" +
        (c.value("help", std::string()).empty() ? "" : " (" + c["help"].get<std::string>() + ")") +
        ": " + c["screen"].value("message", std::string());
    if (c.contains("fit") && c["fit"].contains("message"))
      md += "; " + c["fit"]["message"].get<std::string>();
    if (c.contains("fit") && c["fit"].contains("meets_data"))
      md += fmt::format("; {} the measurements (training chi2 = {}, p = {} on {} degrees of "
                        "freedom)",
                        c["fit"]["meets_data"].get<bool>() ? "meets" : "does not meet",
                        get(c["fit"], "chi2_train"), get(c["fit"], "meets_data_p"),
                        get(c["fit"], "meets_data_dof"));
    if (c.contains("fit") && c["fit"].contains("params") && !c["fit"]["params"].empty()) {
      md += "; refitted avatar parameters:";
      for (const auto& [k, v] : c["fit"]["params"].items()) md += " " + k + " = " + num(v);
    }
    md += "\n";
  }
  if (!doc.value("confounded_pairs", json::array()).empty()) {
    md += "\n## Confounded signatures\n\n";
    for (const auto& p : doc["confounded_pairs"])
      md += fmt::format("- {} and {}: cosine of the signatures {}\n", num(p["a"]), num(p["b"]),
                        get(p, "cosine"));
  }
  if (doc.contains("separating_measurement") && !doc["separating_measurement"].is_null()) {
    const json& s = doc["separating_measurement"];
    md +=
        fmt::format("\nMeasurement that separates them best: {} of [data.{}] at {} = {} (SI): "
                    "{} against {}, {} measured sigmas apart{}.\n",
                    num(s["column"]), num(s["data"]), num(s["condition"]), get(s, "value_si"),
                    get(s, "prediction_a"), get(s, "prediction_b"), get(s, "difference_in_sigmas"),
                    s.value("separates", false) ? "" : " (not enough to separate them)");
  }
  if (doc.contains("heldout"))
    md += fmt::format("\n## Held-out error\n\nMean squared standardised residual on the held-out "
                      "points: {} with the refitted avatar, {} with the answer's model.\n",
                      get(doc["heldout"], "mean_sq_before"), get(doc["heldout"], "mean_sq_after"));
  if (doc.contains("extended_avatar"))
    md += "\nExtended avatar: `" + doc["extended_avatar"].get<std::string>() + "`.\n";
  if (doc.contains("runs"))
    md += fmt::format(
        "\n{} simulations ({} answered from the log or cache) on {} run group(s), {} s.\n",
        num(doc["runs"]["simulations"]), num(doc["runs"]["cache_hits"]), num(doc["runs"]["groups"]),
        get(doc, "wall_seconds"));
  md += "\nFiles: `diagnosis.json` (everything above), `residuals.csv` (every point before and "
        "after), `runs.tsv` (every simulation), plots by `scripts/plot_diagnosis.py DIR`.\n";
  return md;
}

void write_residuals_csv(const std::filesystem::path& path, const std::vector<ResidualRow>& rows) {
  std::string s = "data,row,column,conditions,first_condition,held_out,measured,sigma,avatar,"
                  "avatar_residual,extended,extended_residual\n";
  for (const auto& r : rows)
    s += fmt::format("{},{},{},{},{:.10g},{},{:.10g},{:.10g},{:.10g},{:.6g},{:.10g},{:.6g}\n",
                     r.data, r.row + 1, r.column, r.conditions, r.first_condition,
                     r.held_out ? 1 : 0, r.measured, r.sigma, r.avatar, r.avatar_residual,
                     r.extended, r.extended_residual);
  io::write_text_atomic(path, s);
}

} // namespace pstac::studies
