#!/usr/bin/python3
"""Plots a calibration study's trial history: per stage, the response of every replicate
against the parameter with the replicate means in trial order, the target and its tolerance
band. Usage: plot_calibration.py STUDY_DIR  (writes STUDY_DIR/calibration.png)."""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


STAGES = [
    ("ve1", "mu_pp", "VE1: bead-bead friction", "angle of repose [deg]"),
    ("ve2", "mu_pv", "VE2: bead-vessel friction", "angle of repose [deg]"),
    ("vmax", "v_max [m/s]", "rheometer: V_max", "flow energy [mJ]"),
]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    study = Path(sys.argv[1])
    rows = list(csv.DictReader(open(study / "trials.csv")))
    summary = json.loads((study / "calibration.json").read_text())
    keys = {"ve1": "mu_pp", "ve2": "mu_pv", "vmax": "v_max"}
    present = [s for s in STAGES if any(r["stage"] == s[0] for r in rows)]
    if not present:
        sys.exit("no trials in " + str(study / "trials.csv"))
    fig, axes = plt.subplots(1, len(present), figsize=(5.5 * len(present), 4.5), squeeze=False)
    for ax, (stage, col, title, ylabel) in zip(axes[0], present):
        sr = [r for r in rows if r["stage"] == stage]
        scale = 1e3 if stage == "vmax" else 1.0
        x = [float(r[col]) * scale for r in sr]
        y = [float(r["response"]) * scale for r in sr]
        ax.plot(x, y, "o", color="0.6", ms=4, label="replicates")
        trials = sorted({int(r["trial"]) for r in sr})
        mx, my = [], []
        for t in trials:
            tr = [r for r in sr if int(r["trial"]) == t]
            mx.append(float(tr[0][col]) * scale)
            my.append(sum(float(r["response"]) for r in tr) / len(tr) * scale)
        ax.plot(mx, my, "b-", lw=0.8)
        for k, (a, b) in enumerate(zip(mx, my)):
            ax.annotate(str(k + 1), (a, b), textcoords="offset points", xytext=(4, 4), fontsize=8)
        st = summary["stages"].get(keys[stage], {})
        if stage != "vmax" and "target" in st:
            t, tol = st["target"], st["tolerance"]
            ax.axhspan(t - tol, t + tol, color="g", alpha=0.15, label=f"target {t:.1f} ± {tol:.1f}")
            ax.axhline(t, color="g", lw=1)
        elif stage == "vmax" and "measured_energy_J" in st:
            t = st["measured_energy_J"] * 1e3
            tol = st["tolerance"] * t
            ax.axhspan(t - tol, t + tol, color="g", alpha=0.15, label="measured ± tolerance")
            ax.axhline(t, color="g", lw=1)
        if st.get("converged"):
            ax.axvline(st["value"] * scale, color="r", ls="--", lw=1,
                       label=f"result {st['value'] * scale:.4g}")
        ax.set_xlabel(col.replace("v_max [m/s]", "V_max [mm/s]"))
        ax.set_ylabel(ylabel)
        ax.set_title(title + ("" if st.get("converged") else " (NOT converged)"))
        ax.legend(fontsize=8)
    fig.suptitle("calibration trials (numbers: trial order, line: replicate means)")
    fig.tight_layout()
    out = study / "calibration.png"
    fig.savefig(out, dpi=120)
    print("wrote", out)


if __name__ == "__main__":
    main()
