#!/usr/bin/python3
"""Plot a calibrate_rock study: the response (failure load or sigma_c) against the strength
factor with the target band (left), and the load-displacement curves of the trials (right).

Usage: /usr/bin/python3 scripts/plot_rock_calibration.py STUDY_DIR [--out PNG]

STUDY_DIR is the study's output directory. Reads from it:
  trials.csv        phase, trial, seed, factor, strengths, failure_load [N], ucs [Pa], ...,
                    run_dir (one line per point-load run)
  calibration.json  target (failure_load_N or ucs_Pa, tolerance), factor, converged
  RUN_DIR/load_displacement.csv of every run (curves; a missing one is skipped)
Writes PNG (default STUDY_DIR/rock_calibration.png) and prints its path.
"""
import argparse
import csv
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    """Rows of a CSV after its `#` comment lines."""
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study")
    ap.add_argument("--out")
    a = ap.parse_args()
    rows = read_csv(os.path.join(a.study, "trials.csv"))
    with open(os.path.join(a.study, "calibration.json")) as f:
        cal = json.load(f)
    by_load = "failure_load_N" in cal["target"]
    target = cal["target"]["failure_load_N" if by_load else "ucs_Pa"]
    tol = cal["target"]["tolerance"]
    scale, unit, column = (1.0, "N", "failure_load [N]") if by_load else (1e-6, "MPa", "ucs [Pa]")

    fig, (left, right) = plt.subplots(1, 2, figsize=(11.0, 4.2))
    left.axhspan(target * (1 - tol) * scale, target * (1 + tol) * scale, color="0.85",
                 label=f"target +- {tol:.0%}")
    for phase, marker, label in (("core", "s", "core made (factor 1)"), ("test", "o", "trials")):
        pts = [(float(r["factor"]), float(r[column]) * scale) for r in rows if r["phase"] == phase]
        if pts:
            left.plot(*zip(*pts), marker, ms=6, mfc="none", label=label)
    for r in rows:
        if r["phase"] == "test":
            left.annotate(r["trial"], (float(r["factor"]), float(r[column]) * scale),
                          textcoords="offset points", xytext=(4, 4), fontsize=7)
    left.axvline(cal["factor"], color="k", lw=0.8, ls=":",
                 label=f"calibrated x {cal['factor']:.4g}"
                 + ("" if cal["converged"] else " (NOT CONVERGED)"))
    left.set_xlabel("bond strength factor (tensile and shear)")
    left.set_ylabel(("failure load P" if by_load else "sigma_c") + f" ({unit})")
    left.set_title("calibrate_rock: response against strength")
    left.legend(fontsize=8, loc="upper left")

    for r in rows:
        path = os.path.join(r["run_dir"], "load_displacement.csv")
        if not os.path.exists(path):
            continue
        curve = read_csv(path)
        keys = list(curve[0].keys()) if curve else []
        disp = next((k for k in keys if k.split(" ")[0] == "displacement"), None)
        load = next((k for k in keys if k.split(" ")[0] == "load"), None)
        if not disp or not load:
            continue
        right.plot([float(c[disp]) * 1e3 for c in curve], [float(c[load]) for c in curve], lw=1,
                   label=f"{r['phase']} {r['trial']}: x {float(r['factor']):.3g}")
    right.set_xlabel("platen displacement (mm)")
    right.set_ylabel("load (N)")
    right.set_title("load-displacement of each run")
    right.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    out = a.out or os.path.join(a.study, "rock_calibration.png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main()
