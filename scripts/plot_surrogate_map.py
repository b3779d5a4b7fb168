#!/usr/bin/python3
"""Process maps: a surrogate's predictions on a two-input grid (predictions.csv of
`scenario = predict` with `grid`), one filled contour per output, beside it the surrogate's
standard deviation where it has one (a Gaussian process), with the design points of the farms
it was trained on overlaid (their own values as numbers). With [query] limits, also the hybrid
map: the probability that every limit holds, the region where it is at least the confidence,
the operator query's answer (a star) and the proposed next points (crosses).
Usage: plot_surrogate_map.py MAP_DIR [FARM_DIR ...]
  -> MAP_DIR/map_OUTPUT.png for each output, MAP_DIR/map_hybrid.png with limits"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def grid_of(rows, a, b, col, xa, xb):
    z = np.full((len(xb), len(xa)), np.nan)
    for r in rows:
        z[xb.index(float(r[b])), xa.index(float(r[a]))] = float(r[col])
    return z


def overlay_design(ax, design, a, b, out=None, label=True):
    pts = [r for r in design if r.get("status", "ok") == "ok"]
    if not pts:
        return
    names = {c.split(" [")[0]: c for c in pts[0].keys()}
    ca, cb = names.get(a), names.get(b)
    if not ca or not cb:
        return
    ax.scatter([float(r[ca]) for r in pts], [float(r[cb]) for r in pts], c="w", edgecolors="k",
               s=28, label="design points" if label else None, zorder=3, clip_on=False)
    col = names.get(out) if out else None
    if col:
        for r in pts:
            if r[col]:
                ax.annotate(f"{float(r[col]):.3g}", (float(r[ca]), float(r[cb])), fontsize=6,
                            xytext=(3, 3), textcoords="offset points", color="w")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    design = []
    for farm in sys.argv[2:]:
        design += list(csv.DictReader(open(os.path.join(farm, "results.csv"))))
    rows = list(csv.DictReader(open(os.path.join(d, "predictions.csv"))))
    cols = list(rows[0].keys())
    if len(cols) < 3:
        sys.exit("plot_surrogate_map: needs two inputs and at least one output")
    a, b = cols[0], cols[1]
    outputs = [c for c in cols[2:] if not c.endswith("_sd") and c != "p_within"]
    xa = sorted({float(r[a]) for r in rows})
    xb = sorted({float(r[b]) for r in rows})
    for out in outputs:
        has_sd = out + "_sd" in cols
        fig, axes = plt.subplots(1, 2 if has_sd else 1, figsize=(11.5 if has_sd else 6.2, 4.8),
                                 squeeze=False)
        z = grid_of(rows, a, b, out, xa, xb)
        ax = axes[0][0]
        cs = ax.contourf(xa, xb, z, levels=20, cmap="viridis")
        ax.contour(xa, xb, z, levels=10, colors="k", linewidths=0.4)
        fig.colorbar(cs, ax=ax, label=out)
        overlay_design(ax, design, a, b, out)
        ax.set_title(f"surrogate map: {out}", fontsize=10)
        if has_sd:
            ax2 = axes[0][1]
            s = grid_of(rows, a, b, out + "_sd", xa, xb)
            cs2 = ax2.contourf(xa, xb, s, levels=20, cmap="magma")
            fig.colorbar(cs2, ax=ax2, label=out + " standard deviation")
            overlay_design(ax2, design, a, b, label=False)
            ax2.set_title("its uncertainty (1 sd)", fontsize=10)
        for ax in axes[0]:
            ax.set_xlabel(a)
            ax.set_ylabel(b)
        if design:
            axes[0][0].legend(loc="lower right", fontsize=8)
        fig.tight_layout()
        path = os.path.join(d, "map_" + out + ".png")
        fig.savefig(path, dpi=120)
        plt.close(fig)
        print("plot_surrogate_map: wrote", path)
    if "p_within" not in cols:
        return
    q = json.load(open(os.path.join(d, "query.json")))
    p = grid_of(rows, a, b, "p_within", xa, xb)
    fig, ax = plt.subplots(figsize=(6.6, 5.0))
    cs = ax.contourf(xa, xb, p, levels=np.linspace(0, 1, 11), cmap="RdYlGn")
    fig.colorbar(cs, ax=ax, label="probability that every limit holds")
    ax.contour(xa, xb, p, levels=[q["confidence"]], colors="k", linewidths=1.6)
    ax.contour(xa, xb, p, levels=[0.5], colors="k", linewidths=0.8, linestyles="dashed")
    overlay_design(ax, design, a, b)
    ans = q.get("answer")
    if ans:
        ax.scatter([ans["inputs"][a]], [ans["inputs"][b]], marker="*", s=260, c="gold",
                   edgecolors="k", zorder=4, clip_on=False, label=f"largest {q['maximize']}")
    prop = os.path.join(d, "proposed.csv")
    if os.path.exists(prop):
        pr = list(csv.DictReader(open(prop)))
        names = {c.split(" [")[0]: c for c in (pr[0].keys() if pr else [])}
        if pr and a in names and b in names:
            ax.scatter([float(r[names[a]]) for r in pr], [float(r[names[b]]) for r in pr],
                       marker="x", s=60, c="b", zorder=4, clip_on=False,
                       label="proposed next points")
    ax.set_xlabel(a)
    ax.set_ylabel(b)
    ax.set_title(f"hybrid map: {q['limits']}\nsolid: P = {q['confidence']}, dashed: P = 0.5",
                 fontsize=9)
    ax.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    path = os.path.join(d, "map_hybrid.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print("plot_surrogate_map: wrote", path)


if __name__ == "__main__":
    main()
