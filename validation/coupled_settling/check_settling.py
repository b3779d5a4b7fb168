#!/usr/bin/python3
"""A single sphere settling from rest to its terminal velocity (unresolved CFD-DEM).

Physics: a glass sphere (d = 0.5 mm, 2500 kg/m3) released at rest in a closed tank of a
glycerol-water mixture (1000 kg/m3, 10 mPa.s), the case of config/coupled/settling-sphere.ini
(the constants below are that file's). Reference: the sphere's equation of motion with
Schiller & Naumann's drag (C_D = 24/Re (1 + 0.15 Re^0.687)), gravity and buoyancy,
    m dv/dt = (m - rho_f V) g - 3 pi mu d v (1 + 0.15 Re^0.687),   Re = rho_f |v| d / mu,
integrated here (RK4); its terminal velocity solves the right-hand side = 0 (bisection). The
model has no added mass or history force, so neither has the reference: the case checks the
coupling (drag from the gathered fluid velocity, buoyancy from the fluid's hydrostatic pressure
gradient, DEM steps sub-cycled in the fluid step), not the sphere's unsteady hydrodynamics.

Judged (tolerances set before the runs were compared):
- one-way (the fluid feels nothing): terminal velocity within 0.5 % of Schiller-Naumann, and
  the velocity history within 2 % of the terminal velocity at every fluid step;
- two-way: terminal velocity within 2 %. The reaction, spread by the tent over two cells
  (10 diameters each), drags the fluid around the sphere along with it; a point force smeared
  over a blob of radius a moves the fluid at its centre by about F / (6 pi mu a), a share
  d / (2 a) of the slip: 5 % for a = one cell, less as the tent spreads it over two;
- rank independence: the two-way run on 1 and on 4 ranks against 2 ranks, 1e-9 relative.
Usage: check_settling.py WORK_DIR [PLOT.png]
"""
import csv
import math
import os
import sys

D, RHO_P, RHO_F, MU, G = 0.5e-3, 2500.0, 1000.0, 0.01, 9.81
V = math.pi * D ** 3 / 6.0
M = RHO_P * V


def drag(v):
    """Schiller-Naumann drag magnitude at settling speed v >= 0."""
    re = RHO_F * v * D / MU
    return 3.0 * math.pi * MU * D * v * (1.0 + 0.15 * re ** 0.687)


def rate(v):
    return ((M - RHO_F * V) * G - drag(v)) / M


def terminal():
    lo, hi = 0.0, (M - RHO_F * V) * G / (3.0 * math.pi * MU * D)  # Stokes' speed is above it
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if rate(mid) > 0.0 else (lo, mid)
    return 0.5 * (lo + hi)


def reference(times):
    """Settling speed of the equation of motion at the given (increasing) times, from rest."""
    out, v, t, h = [], 0.0, 0.0, 1e-5
    for target in times:
        while t < target - 1e-15:
            s = min(h, target - t)
            k1 = rate(v)
            k2 = rate(v + 0.5 * s * k1)
            k3 = rate(v + 0.5 * s * k2)
            k4 = rate(v + s * k3)
            v += s / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            t += s
        out.append(v)
    return out


def series(run):
    with open(os.path.join(run, "coupling.csv")) as f:
        rows = list(csv.DictReader(f))
    t = [float(r["time [s]"]) for r in rows]
    v = [-float(r["particle_velocity_z [m/s]"]) for r in rows]
    return t, v


def tail_mean(t, v, share=0.2):
    start = t[-1] * (1.0 - share)
    vals = [b for a, b in zip(t, v) if a >= start]
    return sum(vals) / len(vals)


def verdict(name, value, ref, tol):
    err = value / ref - 1.0
    ok = abs(err) <= tol
    print(f"{'PASS' if ok else 'FAIL'}  {name}: {value:.6g} against {ref:.6g} "
          f"({err:+.3%}, tolerance {tol:.1%})")
    return ok


def main():
    work = sys.argv[1]
    vt = terminal()
    re_t = RHO_F * vt * D / MU
    print(f"INFO  Schiller-Naumann terminal velocity {vt * 1e3:.4f} mm/s (Re {re_t:.3f}), "
          f"relaxation time {RHO_P * D * D / (18 * MU) * 1e3:.2f} ms")
    ok = True
    t1, v1 = series(os.path.join(work, "one-way"))
    ok &= verdict("one-way terminal velocity (m/s)", tail_mean(t1, v1), vt, 0.005)
    ref1 = reference(t1)
    dev = max(abs(a - b) for a, b in zip(v1, ref1)) / vt
    print(f"{'PASS' if dev <= 0.02 else 'FAIL'}  one-way velocity history: largest deviation "
          f"from the equation of motion {dev:.3%} of the terminal velocity (tolerance 2.0%)")
    ok &= dev <= 0.02
    t2, v2 = series(os.path.join(work, "two-way"))
    ok &= verdict("two-way terminal velocity (m/s)", tail_mean(t2, v2), vt, 0.02)
    for run, ranks in (("two-way-1rank", "1 rank"), ("two-way-4ranks", "4 ranks")):
        t3, v3 = series(os.path.join(work, run))
        diff = (max(abs(a - b) for a, b in zip(v2, v3)) / vt if len(v2) == len(v3)
                else float("inf"))
        print(f"{'PASS' if diff <= 1e-9 else 'FAIL'}  two-way on {ranks} against 2 ranks: "
              f"largest velocity difference {diff:.2e} of the terminal velocity (tolerance 1e-9)")
        ok &= diff <= 1e-9
    if len(sys.argv) > 2:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("INFO  no matplotlib: no plot")
        else:
            fig, ax = plt.subplots(figsize=(6.4, 4.0))
            tr = [i * 1e-4 for i in range(int(t1[-1] / 1e-4) + 1)]
            ax.plot([x * 1e3 for x in tr], [x * 1e3 for x in reference(tr)], "k-", lw=1,
                    label="Schiller-Naumann equation of motion")
            ax.plot([x * 1e3 for x in t1], [x * 1e3 for x in v1], "o", ms=3, mfc="none",
                    label="pstac one-way")
            ax.plot([x * 1e3 for x in t2], [x * 1e3 for x in v2], "+", ms=4,
                    label="pstac two-way")
            ax.axhline(vt * 1e3, color="0.6", lw=0.8, ls="--")
            ax.set_xlabel("time (ms)")
            ax.set_ylabel("settling velocity (mm/s)")
            ax.set_title("0.5 mm glass sphere in 10 mPa.s fluid, cells of 10 d")
            ax.legend(loc="lower right")
            fig.tight_layout()
            fig.savefig(sys.argv[2], dpi=120)
            print(f"INFO  plot {sys.argv[2]}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
