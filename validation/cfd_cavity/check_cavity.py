#!/usr/bin/env python3
"""Lid-driven cavity against Ghia, Ghia & Shin (1982): u on the vertical centre line, v on the
horizontal one, interpolated linearly from pstac's probe lines to Ghia's points.

Usage: check_cavity.py RUN_DIR RE MAX_ERROR [PNG]
Prints one PASS/FAIL line per profile: the largest |pstac - Ghia| over Ghia's points, in units
of the lid speed (1 m/s in the configs), against MAX_ERROR. Re 400's v at x = 0.9063 (-0.23827,
flagged as a misprint in the data notes) is reported but not judged. Writes PNG when given."""
import csv
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
MISPRINT = {("v", 0.9063, 400)}


def ghia(re):
    rows = {"u": [], "v": []}
    with open(os.path.join(HERE, "data", "ghia1982_re100_re400.csv")) as f:
        lines = [l for l in f if not l.startswith("#")]
    for r in csv.DictReader(lines):
        rows[r["section"]].append((float(r["coord"]), float(r["Re%d" % re])))
    return {k: np.array(sorted(v)) for k, v in rows.items()}


def probe(run, name, along, comp):
    data = np.genfromtxt(os.path.join(run, "line_%s.csv" % name), delimiter=",", names=True)
    return data[along], data[comp]


def main():
    run, re, tol = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    png = sys.argv[4] if len(sys.argv) > 4 else None
    ref = ghia(re)
    y, u = probe(run, "vertical", "y_m", "u_ms")
    x, v = probe(run, "horizontal", "x_m", "v_ms")
    failures = 0
    for name, (s, f), table in (("u(x=0.5)", (y, u), ref["u"]), ("v(y=0.5)", (x, v), ref["v"])):
        comp = name[0]
        judged = [(c, g) for c, g in table if (comp, c, re) not in MISPRINT]
        err = [abs(np.interp(c, s, f) - g) for c, g in judged]
        worst = int(np.argmax(err))
        rms = float(np.sqrt(np.mean(np.square(err))))
        ok = max(err) <= tol
        failures += not ok
        print("%s  cavity Re %d %s: max error=%.4f at %.4f (rms %.4f, %d points) tolerance=%.4f"
              % ("PASS" if ok else "FAIL", re, name, max(err), judged[worst][0], rms, len(err), tol))
        for c, g in table:
            if (comp, c, re) in MISPRINT:
                print("INFO  cavity Re %d %s at %.4f: value=%.4f Ghia=%.4f (misprint, not judged)"
                      % (re, name, c, np.interp(c, s, f), g))
    if png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(10, 4.5))
        ax[0].plot(u, y, "-", label="pstac")
        ax[0].plot(ref["u"][:, 1], ref["u"][:, 0], "o", mfc="none", label="Ghia et al. 1982")
        ax[0].set_xlabel("u / U on x = 0.5")
        ax[0].set_ylabel("y / L")
        ax[1].plot(x, v, "-", label="pstac")
        ax[1].plot(ref["v"][:, 0], ref["v"][:, 1], "o", mfc="none", label="Ghia et al. 1982")
        ax[1].set_xlabel("x / L")
        ax[1].set_ylabel("v / U on y = 0.5")
        for a in ax:
            a.grid(alpha=0.3)
            a.legend()
        fig.suptitle("Lid-driven cavity, Re = %d" % re)
        fig.tight_layout()
        fig.savefig(png, dpi=120)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
