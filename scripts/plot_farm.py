#!/usr/bin/python3
"""Plots a farm's results.csv: each output against the first factor, one line per value of
the second (full factorial), or the first two factors coloured by the output (lhs, sobol).
Usage: plot_farm.py FARM_DIR [OUTPUT ...]   -> FARM_DIR/farm_OUTPUT.png"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main():
    d = sys.argv[1]
    rows = [r for r in csv.DictReader(open(os.path.join(d, "results.csv"))) if r["status"] == "ok"]
    if not rows:
        sys.exit("plot_farm: no finished point in results.csv")
    cols = list(rows[0].keys())
    tail = cols.index("status")
    # Factors come before the outputs; farm.json says how many points, not how many factors,
    # so the factors are the columns of config.ini's [factor.*] sections.
    names = []
    for line in open(os.path.join(d, "config.ini")):
        line = line.strip()
        if line.startswith("[factor.") and line.endswith("]"):
            names.append(line[len("[factor."):-1])
    factors = [c for c in cols[1:tail] if c.split(" [")[0] in names]
    outputs = [c for c in cols[1:tail] if c not in factors]
    if len(sys.argv) > 2:
        outputs = [c for c in outputs if c.split(" [")[0] in sys.argv[2:]]
    for out in outputs:
        fig, ax = plt.subplots(figsize=(6, 4.2))
        x = [number(r[factors[0]]) for r in rows]
        y = [number(r[out]) for r in rows]
        if len(factors) == 1 or None in x:
            ax.plot(x, y, "o-")
        else:
            second = [r[factors[1]] for r in rows]
            distinct = sorted(set(second), key=lambda s: number(s) if number(s) is not None else s)
            if len(distinct) <= 10:  # levels: one line each
                for level in distinct:
                    pts = sorted((xi, yi) for xi, yi, s in zip(x, y, second) if s == level and yi is not None)
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"{factors[1]} = {level}")
                ax.legend(fontsize=8)
            else:  # a space-filling design: the two factors, coloured by the output
                sc = ax.scatter(x, [number(s) for s in second], c=y, cmap="viridis")
                fig.colorbar(sc, ax=ax, label=out)
                ax.set_ylabel(factors[1])
        ax.set_xlabel(factors[0])
        if len(factors) == 1 or len(set(r[factors[1]] for r in rows)) <= 10:
            ax.set_ylabel(out)
        ax.set_title(f"{os.path.basename(os.path.normpath(d))}: {out}", fontsize=10)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        path = os.path.join(d, "farm_" + out.split(" [")[0] + ".png")
        fig.savefig(path, dpi=120)
        plt.close(fig)
        print("plot_farm: wrote", path)


if __name__ == "__main__":
    main()
