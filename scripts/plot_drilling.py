#!/usr/bin/python3
"""Plot a virtual drilling run: the bit's depth against time with the fitted rate of
penetration, the torque on bit, and the grains cut loose; with several run directories, their
depth curves side by side (e.g. two weights on bit).

Usage: /usr/bin/python3 scripts/plot_drilling.py RUN_DIR [RUN_DIR ...] [--out PNG]

Reads drilling.csv (time, depth, speed, force, torque, cuttings) and summary.json (drilling.*)
from each RUN_DIR. Writes PNG (default FIRST_RUN_DIR/drilling.png) and prints its path.
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    """drilling.csv -> dict of column -> list of floats (comment lines skipped)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return {k: [float(r[k]) for r in rows] for k in (rows[0].keys() if rows else [])}


def read_summary(path):
    """summary.json's drilling.* keys, flat or nested."""
    if not os.path.exists(path):
        return {}
    s = json.load(open(path))
    flat = {k[len("drilling."):]: v for k, v in s.items() if k.startswith("drilling.")}
    return flat or s.get("drilling", {})


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out")
    a = ap.parse_args()
    fig, (ax_d, ax_t) = plt.subplots(1, 2, figsize=(12, 4.8), dpi=120)
    ax_c = ax_t.twinx()  # cuttings on the torque panel's right axis
    for run in a.runs:
        path = os.path.join(run, "drilling.csv")
        if not os.path.exists(path):
            sys.exit(f"plot_drilling: {path} not found")
        r, s = read_rows(path), read_summary(os.path.join(run, "summary.json"))
        if not r:
            sys.exit(f"plot_drilling: {path} has no rows")
        label = f"WoB {s.get('wob_N', float('nan')):.4g} N, {s.get('rpm', float('nan')):.4g} rpm"
        rop = s.get("rate_of_penetration_m_per_s")
        if rop:
            label += f": RoP {rop * 1e3:.3g} mm/s"
        t_ms = [t * 1e3 for t in r["time"]]
        (line,) = ax_d.plot(t_ms, [d * 1e3 for d in r["depth"]], label=label)
        ax_t.plot(t_ms, [abs(q) * 1e3 for q in r["torque"]], color=line.get_color(), lw=1,
                  label=f"torque ({os.path.basename(os.path.normpath(run))})")
        ax_c.plot(t_ms, r["cuttings"], color=line.get_color(), ls="--", lw=1)
        if s.get("target_depth_m"):
            ax_d.axhline(s["target_depth_m"] * 1e3, color="grey", ls=":", lw=1)
    ax_d.set_xlabel("time (ms)")
    ax_d.set_ylabel("depth below the core's top (mm)")
    ax_d.set_title("depth against time (dotted: target depth)")
    ax_d.grid(alpha=0.3)
    ax_d.legend(fontsize=8)
    ax_t.set_xlabel("time (ms)")
    ax_t.set_ylabel("torque on bit (N mm)")
    ax_c.set_ylabel("grains cut loose (dashed)")
    ax_t.set_title("torque and cuttings")
    ax_t.grid(alpha=0.3)
    fig.tight_layout()
    out = a.out or os.path.join(a.runs[0], "drilling.png")
    fig.savefig(out)
    print(out)


if __name__ == "__main__":
    main()
