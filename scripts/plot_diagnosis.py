#!/usr/bin/python3
"""Plots the result of a diagnosis study (scenario = diagnose, docs/diagnosis.md).

Usage: plot_diagnosis.py RESULTS_DIR

Reads RESULTS_DIR/residuals.csv and RESULTS_DIR/diagnosis.json and writes, into RESULTS_DIR:
  diagnosis_fit.png         one panel per (data set, compared column): the measured values
                            (error bars: sigma) against the first condition, training points
                            filled and held-out points open, with the refitted avatar and the
                            answer's (extended) model; the figure title is the answer;
  diagnosis_residuals.png   standardised residuals before (avatar) and after (extended)
                            against the first condition, with the +-2 band;
  diagnosis_candidates.png  per candidate: the screening gain against its 1-dof threshold and,
                            for the refitted ones, the held-out chi2 gain against gain_sigmas
                            times its scatter; accepted candidates in green.
Values in the files are SI; columns whose name contains "angle" are shown in degrees and
those containing "time" in microseconds.
"""
import csv
import json
import math
import re
import sys
import textwrap
from pathlib import Path

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

# SI unit of the measured-data units that are not SI themselves (src/io/measured_data.cpp).
SI_OF = {"%": "-", "": "-", "mm": "m", "um": "m", "ms": "s", "us": "s", "g": "kg", "mN": "N",
         "N mm": "N m", "mN m": "N m", "mJ": "J", "mJ/mm": "J/m", "mJ/g": "J/kg",
         "mm/s": "m/s", "rpm": "rad/s", "deg": "rad", "g/mL": "kg/m3", "kPa": "Pa"}


def rad_to_deg(v):
    return np.asarray(v, dtype=float) * 180.0 / math.pi


def s_to_us(v):
    return np.asarray(v, dtype=float) * 1e6


def as_si(v):
    return np.asarray(v, dtype=float)


# Size of one unit of the measured file in SI, for the units shown as the file gives them.
TO_SI = {"mm": 1e-3, "um": 1e-6, "ms": 1e-3, "us": 1e-6, "g": 1e-3, "mN": 1e-3, "mJ": 1e-3,
         "mm/s": 1e-3, "deg": math.pi / 180.0, "kPa": 1e3, "N mm": 1e-3, "mN m": 1e-3}


def display(name, file_unit):
    """(conversion from SI, unit label) for a column or condition called `name`: the file's own
    unit where it is a plain multiple of SI, else SI (angles in degrees, times in µs)."""
    if file_unit in TO_SI:
        f = TO_SI[file_unit]
        return (lambda v: np.asarray(v, dtype=float) / f), file_unit.replace("um", "µm").replace(
            "us", "µs")
    if "angle" in name:
        return rad_to_deg, "deg"
    if "time" in name:
        return s_to_us, "µs"
    return as_si, SI_OF.get(file_unit, file_unit)


def read_rows(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            for k in ("first_condition", "measured", "sigma", "avatar", "avatar_residual",
                      "extended", "extended_residual"):
                r[k] = float(r[k])
            r["held_out"] = r["held_out"] == "1"
            rows.append(r)
    return rows


def panels(rows, doc):
    """[(data, column, x-axis label, x conversion, y label, y conversion, rows), ...]."""
    info = {d["name"]: d for d in doc.get("data", [])}
    out = {}
    for r in rows:
        out.setdefault((r["data"], r["column"]), []).append(r)
    result = []
    for (data, column), rs in out.items():
        d = info.get(data, {})
        conds = d.get("conditions", [])
        if conds:
            xf, xu = display(conds[0]["column"], conds[0].get("unit", ""))
            xlabel = f"{conds[0]['column']} [{xu}]"
        else:
            xf, xlabel = as_si, "row"
        unit = next((c.get("unit", "") for c in d.get("compare", []) if c["column"] == column), "")
        yf, yu = display(column, unit)
        rs.sort(key=lambda r: r["first_condition"])
        result.append((data, column, xlabel, xf, f"{column} [{yu}]", yf, rs))
    return result


def grid(n, width=4.6, height=3.6):
    cols = min(3, max(1, n))
    nrows = max(1, math.ceil(n / cols))
    fig, axes = plt.subplots(nrows, cols, figsize=(width * cols, height * nrows + 0.9),
                             squeeze=False)
    flat = axes.ravel()
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat


def finish(fig, first_ax, title, out):
    """Figure title (wrapped), one legend below the panels, and the file."""
    handles, labels = first_ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    fig.suptitle(textwrap.fill(title, 120), fontsize=9)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.savefig(out, dpi=110)
    plt.close(fig)


def symlog(ax, linthresh):
    """Symmetric log axis (linear within +-linthresh) with plain-number ticks."""
    ax.set_yscale("symlog", linthresh=linthresh)
    lo, hi = ax.get_ylim()
    decades = math.log10(max(abs(lo), abs(hi), linthresh) / linthresh)
    steps = (1, 3) if decades < 3 else (1,)
    ticks = [0.0, linthresh, -linthresh] + [s * m * 10.0 ** e for e in range(-1, 9)
                                            for m in steps for s in (1, -1)
                                            if m * 10.0 ** e > 1.5 * linthresh]
    ax.set_yticks(sorted(t for t in ticks if lo <= t <= hi))
    ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))


def same_model(rows):
    a = np.array([r["avatar"] for r in rows])
    e = np.array([r["extended"] for r in rows])
    return np.allclose(a, e, rtol=1e-12, atol=0.0)


def col(rs, key, f=as_si):
    return f([r[key] for r in rs])


def plot_fit(rows, doc, out):
    ps = panels(rows, doc)
    fig, axes = grid(len(ps))
    unchanged = same_model(rows)
    multi = len({p[0] for p in ps}) > 1
    for ax, (data, column, xlabel, xf, ylabel, yf, rs) in zip(axes, ps):
        x = col(rs, "first_condition", xf)
        y, s = col(rs, "measured", yf), col(rs, "sigma", yf)
        held = np.array([r["held_out"] for r in rs])
        ax.errorbar(x[~held], y[~held], yerr=s[~held], fmt="o", color="k", ms=4, capsize=2,
                    label="measured (training)")
        ax.errorbar(x[held], y[held], yerr=s[held], fmt="o", color="k", mfc="none", ms=5,
                    capsize=2, label="measured (held out)")
        ax.plot(x, col(rs, "avatar", yf), "--", marker=".", color="tab:orange",
                label="avatar refitted" + (" (= extended)" if unchanged else ""))
        if not unchanged:
            ax.plot(x, col(rs, "extended", yf), "-", marker=".", color="tab:green",
                    label="extended (answer)")
        ax.set_title(f"{data}: {column}" if multi else column)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    finish(fig, axes[0], doc.get("summary", ""), out)


def plot_residuals(rows, doc, out):
    ps = panels(rows, doc)
    fig, axes = grid(len(ps))
    unchanged = same_model(rows)
    multi = len({p[0] for p in ps}) > 1
    for ax, (data, column, xlabel, xf, _, _, rs) in zip(axes, ps):
        x = col(rs, "first_condition", xf)
        held = np.array([r["held_out"] for r in rs])
        before, after = col(rs, "avatar_residual"), col(rs, "extended_residual")
        ax.axhspan(-2, 2, color="0.85", label="±2")
        ax.axhline(0, color="0.5", lw=0.8)
        series = [(before, "tab:orange", "o", "avatar")]
        if not unchanged:
            series.append((after, "tab:green", "s", "extended"))
        for r, c, m, name in series:
            ax.plot(x, r, "-", color=c, lw=0.7)
            ax.plot(x[~held], r[~held], m, color=c, ms=4, ls="none", label=name + " (training)")
            ax.plot(x[held], r[held], m, color=c, mfc="none", ms=5, ls="none",
                    label=name + " (held out)")
        if np.nanmax(np.abs(np.concatenate([before, after]))) > 10:
            symlog(ax, 2.0)
        ax.set_title(f"{data}: {column}" if multi else column)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("(measured - model) / sigma")
        ax.grid(alpha=0.3)
    finish(fig, axes[0], "standardised residuals before and after: " + doc.get("summary", ""), out)


def gain_sigmas(results):
    """[diagnose] gain_sigmas of the run (config.ini beside the results), else the default 2."""
    try:
        m = re.search(r"^gain_sigmas\s*=\s*([^\s#]+)", (results / "config.ini").read_text(), re.M)
        return float(m.group(1)) if m else 2.0
    except (OSError, ValueError):
        return 2.0


def bars(ax, names, values, limits, accepted, cause, limit_label):
    """Bars of `values` (NaN: no value) with a short line at each limit; accepted ones green."""
    x = np.arange(len(names))
    vals = np.array(values, dtype=float)
    colors = ["tab:green" if a else "0.6" for a in accepted]
    ax.bar(x, np.nan_to_num(vals), color=colors, edgecolor=["k" if n == cause else "none"
                                                             for n in names], lw=1.5)
    for k, lim in enumerate(limits):
        if lim is not None:
            ax.hlines(lim, k - 0.45, k + 0.45, color="r", lw=2,
                      label=limit_label if k == next(i for i, v in enumerate(limits)
                                                     if v is not None) else None)
    finite = vals[np.isfinite(vals)]
    if finite.size and (finite > 0).all():
        ax.set_yscale("log")
    elif finite.size:
        lims = [v for v in limits if v is not None and v > 0]
        symlog(ax, min(lims) if lims else 1.0)
    for k, v in enumerate(vals):
        if np.isnan(v):
            ax.text(k, 0.02, "none", transform=ax.get_xaxis_transform(), ha="center",
                    fontsize=7, color="0.3")
        else:
            ax.annotate(f"{v:.3g}", (k, v), ha="center", va="bottom" if v >= 0 else "top",
                        fontsize=7)
    ax.set_xticks(x)
    ax.set_xticklabels(names, rotation=20, ha="right", fontsize=8)
    ax.axhline(0, color="0.4", lw=0.8)
    ax.grid(alpha=0.3, axis="y")
    if any(v is not None for v in limits):
        ax.legend(fontsize=7)


def chi2_limit(fit, alpha=0.05):
    """The chi-square value a fit must stay under: the study's own (meets_data_limit), else
    computed here for 1 or 2 degrees of freedom at alpha = 0.05 (None otherwise)."""
    if "meets_data_limit" in fit:
        return fit["meets_data_limit"]
    dof = fit.get("meets_data_dof")
    if dof == 2:
        return -2.0 * math.log(alpha)
    if dof == 1:  # P(chi2_1 > x) = erfc(sqrt(x / 2)): bisection
        lo, hi = 0.0, 100.0
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if math.erfc(math.sqrt(mid / 2)) > alpha else (lo, mid)
        return lo
    return None


def plot_candidates(doc, k_sig, out):
    cands = doc.get("candidates", [])
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.6))
    fig.suptitle(textwrap.fill(doc.get("summary", ""), 120), fontsize=9)
    if not cands:
        why = ("no candidates in the catalogue" if "candidates" in doc
               else f"no candidate judged (answer: {doc.get('answer', '?')})")
        for ax in (a1, a2):
            ax.text(0.5, 0.5, why, ha="center", va="center")
            ax.set_axis_off()
    else:
        names = [c["name"] for c in cands]
        acc = [bool(c.get("accepted")) for c in cands]
        cause = doc.get("cause")
        scr = [c.get("screen", {}) for c in cands]
        bars(a1, names, [s.get("gain", math.nan) for s in scr], [s.get("threshold") for s in scr],
             acc, cause, "1-dof threshold")
        a1.set_title("screening: linearised refit gain of chi2 (training)", fontsize=9)
        fits = [c.get("fit", {}) for c in cands]
        if any("meets_data" in f for f in fits):
            # Nothing held out (holdout = 0): each fit's training chi2 against its limit.
            bars(a2, names, [f.get("chi2_train", math.nan) for f in fits],
                 [chi2_limit(f) for f in fits], [bool(f.get("meets_data")) for f in fits],
                 cause, "chi2 limit at the significance level")
            a2.set_title("training chi2 of each fit (green: meets the data; nothing held out)",
                         fontsize=9)
        else:
            bars(a2, names, [f.get("heldout_chi2_gain", math.nan) for f in fits],
                 [k_sig * f["heldout_chi2_sd"] if "heldout_chi2_sd" in f else None for f in fits],
                 acc, cause, f"{k_sig:g} x sqrt(2 n_held-out)")
            a2.set_title("held-out chi2 gain (none: not refitted, or its runs failed)", fontsize=9)
        for ax in (a1, a2):
            ax.set_xlabel("green: accepted; black edge: the answer's cause", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    results = Path(sys.argv[1])
    doc = json.loads((results / "diagnosis.json").read_text())
    written = []
    csv_path = results / "residuals.csv"
    if doc.get("answer") == "cannot_decide":
        # The study writes no residuals.csv then; one found there is from an earlier run.
        print("plot_diagnosis: answer is cannot_decide; no fit or residual plots")
    elif not csv_path.exists():
        print(f"plot_diagnosis: {csv_path} missing; no fit or residual plots")
    else:
        rows = read_rows(csv_path)
        if rows:
            plot_fit(rows, doc, results / "diagnosis_fit.png")
            plot_residuals(rows, doc, results / "diagnosis_residuals.png")
            written += ["diagnosis_fit.png", "diagnosis_residuals.png"]
    plot_candidates(doc, gain_sigmas(results), results / "diagnosis_candidates.png")
    written.append("diagnosis_candidates.png")
    print(f"plot_diagnosis: wrote {', '.join(written)} in {results}")


if __name__ == "__main__":
    main()
