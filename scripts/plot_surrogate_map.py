#!/usr/bin/python3
"""Process map: a surrogate's predictions on a two-input grid (predictions.csv of
`scenario = predict` with `grid`), one filled contour per output, with the design points of
the farm it was trained on overlaid (their own values as numbers).
Usage: plot_surrogate_map.py MAP_DIR [FARM_DIR]   -> MAP_DIR/map_OUTPUT.png"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    d = sys.argv[1]
    farm = sys.argv[2] if len(sys.argv) > 2 else None
    rows = list(csv.DictReader(open(os.path.join(d, "predictions.csv"))))
    cols = list(rows[0].keys())
    if len(cols) < 3:
        sys.exit("plot_surrogate_map: needs two inputs and at least one output")
    a, b, outputs = cols[0], cols[1], cols[2:]
    xa = sorted({float(r[a]) for r in rows})
    xb = sorted({float(r[b]) for r in rows})
    design = list(csv.DictReader(open(os.path.join(farm, "results.csv")))) if farm else []
    for out in outputs:
        z = np.full((len(xb), len(xa)), np.nan)
        for r in rows:
            z[xb.index(float(r[b])), xa.index(float(r[a]))] = float(r[out])
        fig, ax = plt.subplots(figsize=(6.2, 4.8))
        cs = ax.contourf(xa, xb, z, levels=20, cmap="viridis")
        ax.contour(xa, xb, z, levels=10, colors="k", linewidths=0.4)
        fig.colorbar(cs, ax=ax, label=out)
        pts = [r for r in design if r.get("status") == "ok"]
        col = next((c for c in (design[0].keys() if design else []) if c.split(" [")[0] == out), None)
        if pts:
            ax.scatter([float(r[a]) for r in pts], [float(r[b]) for r in pts], c="w",
                       edgecolors="k", s=28, label="design points")
            if col:
                for r in pts:
                    ax.annotate(f"{float(r[col]):.3g}", (float(r[a]), float(r[b])), fontsize=6,
                                xytext=(3, 3), textcoords="offset points", color="w")
            ax.legend(loc="lower right", fontsize=8)
        ax.set_xlabel(a)
        ax.set_ylabel(b)
        ax.set_title(f"surrogate map: {out}", fontsize=10)
        fig.tight_layout()
        path = os.path.join(d, "map_" + out + ".png")
        fig.savefig(path, dpi=120)
        plt.close(fig)
        print("plot_surrogate_map: wrote", path)


if __name__ == "__main__":
    main()
