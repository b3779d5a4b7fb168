#!/usr/bin/python3
"""Plots a fill-height study: dE/dh against depth below the bed surface for every fill, with
its fitted line dashed in the same colour (as thesis figure 6.7), and the table of slopes,
intercepts and N-RMS errors. Usage: plot_fill_height.py STUDY_DIR (writes fill_height.png)."""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    study = Path(sys.argv[1])
    rows = list(csv.DictReader(open(study / "fill_height.csv")))
    fig, ax = plt.subplots(figsize=(7, 5))
    for k, r in enumerate(rows):
        run = Path(r["run_dir"])
        if not run.is_absolute() and not run.exists():
            run = study / run.name
        d = np.loadtxt(run / "rheometer.csv", delimiter=",", skiprows=1, ndmin=2)
        depth = (d[0, 1] - d[:, 1]) * 1e3
        color = f"C{k}"
        nrms = r["nrms_vs_tallest [%]"]
        ax.plot(depth, d[:, 4], color=color, lw=1,
                label=f"H = {float(r['fill [eta]']):.2g} eta, N-RMS {nrms} %")
        slope, icpt = float(r["slope [J/m2]"]), float(r["intercept [J/m]"])
        x = np.array([0.0, depth.max()])
        ax.plot(x, slope * x * 1e-3 + icpt, "--", color=color, lw=1)
    ax.set_xlabel("blade depth below the bed surface [mm]")
    ax.set_ylabel("dE/dh [mJ/mm]")
    ax.set_title("fill-height study (dashed: line fits)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    out = study / "fill_height.png"
    fig.savefig(out, dpi=120)
    print("wrote", out)


if __name__ == "__main__":
    main()
