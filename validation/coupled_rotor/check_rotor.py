#!/usr/bin/python3
"""A rotor driven by a constant torque in a viscous annulus (circular Couette flow).

Physics: a cylinder of radius R1 = 10 mm, free to spin about its axis under a drive torque T,
inside a fixed cylinder of R2 = 20 mm, a column L = 2 mm long and periodic along the axis (an
infinitely long annulus), filled with a fluid of 1000 kg/m3 and 0.1 Pa.s; the case of
config/coupled/torque-driven-rotor.ini (the constants below are that file's). Both cylinders
are DEM meshes the fluid sees (direct forcing on their triangles); the rotor's spin is its
force-controlled motion with a moment of inertia, fed by the fluid's torque. Reference: the
steady circular Couette flow, u(r) = A r + B / r with u(R1) = omega R1 and u(R2) = 0, whose
torque on a length L of the inner cylinder is
    M = 4 pi mu L omega R1^2 R2^2 / (R2^2 - R1^2),
so the rotor settles where M balances T: omega = T (R2^2 - R1^2) / (4 pi mu L R1^2 R2^2)
= 1 rad/s (Reynolds number omega R1 (R2 - R1) / nu = 1; Taylor's vortices need ~ 1700 times the
Taylor number this flow has).

Judged (tolerances set before the runs were compared):
- steady state reached: the spin changes by less than 0.2 % over the last 0.5 s, and the
  fluid's torque on the rotor balances the drive within 0.5 % (the feedback works: without
  it the rotor would spin up for ever);
- the spin against Couette's: within 10 % with cells of 1 mm (a gap of 10 cells). The kernel
  makes the fluid follow each surface's velocity as an average over about two cells, so the
  surface the fluid feels is a fraction of a cell off the markers; a quarter of a cell at each
  cylinder, narrowing the gap, changes R1^2 R2^2 / (R2^2 - R1^2) by 8 %;
- refined (a second run with cells of 2/3 mm, `refined` in run_rotor.sh, label long): the error
  smaller than the coarse run's, and the first-order extrapolation of the two (the kernel's
  offset scales with the cell) within 3 % of Couette's.
- rank independence (PSTAC_ROTOR_RANKS: the first 0.1 s on 1, 2 and 4 ranks): the spin's
  history on 1 and 4 ranks within 1e-9 of the final spin from 2 ranks' (the forcing's sums
  are in the same order on any layout; the pressure solve's iterations are not);
Informative: the fluid's torque on the stator, which exceeds T by the torque the forcing band
also passes to the fluid outside the stator (that fluid turns slowly backwards; the box walls
hold it); a solid wall would pass none.
Usage: check_rotor.py PLOT.png RUN_DIR [RUN_DIR_REFINED]
"""
import csv
import math
import os
import re
import sys

R1, R2, L, MU, T = 10e-3, 20e-3, 2e-3, 0.1, 3.35e-7
OMEGA_REF = T * (R2 ** 2 - R1 ** 2) / (4.0 * math.pi * MU * L * R1 ** 2 * R2 ** 2)


def cell_width(run):
    """The fluid cell width along x from the run's config.ini ([grid] lo, hi, cells_x)."""
    with open(os.path.join(run, "config.ini")) as f:
        text = f.read()
    grid = text[text.index("[grid]"):]
    grid = grid[:grid.find("\n[", 1)] if "\n[" in grid[1:] else grid
    cells = int(re.search(r"^cells_x\s*=\s*(\d+)", grid, re.M).group(1))
    return 48e-3 / cells  # the box is 48 mm wide


def series(run):
    with open(os.path.join(run, "coupling.csv")) as f:
        rows = list(csv.DictReader(f))
    t = [float(r["time [s]"]) for r in rows]
    w = [float(r["rotor_omega_z [rad/s]"]) for r in rows]
    m_rotor = [float(r["rotor_fluid_torque_z [N m]"]) for r in rows]
    m_stator = [float(r["stator_fluid_torque_z [N m]"]) for r in rows]
    return t, w, m_rotor, m_stator


def line(ok, text):
    print(f"{'PASS' if ok else 'FAIL'}  {text}")
    return ok


def judge_run(run):
    """PASS/FAIL lines of one run; returns (all passed, cell width, final spin, series)."""
    h = cell_width(run)
    t, w, mr, ms = series(run)
    tag = f"cells of {h * 1e3:.3g} mm"
    earlier = min(range(len(t)), key=lambda i: abs(t[i] - (t[-1] - 0.5)))
    drift = abs(w[-1] / w[earlier] - 1.0)
    ok = line(drift <= 0.002, f"{tag}: steady spin, change over the last 0.5 s {drift:.3%} "
              "(tolerance 0.2%)")
    balance = abs(-mr[-1] / T - 1.0)
    ok &= line(balance <= 0.005, f"{tag}: fluid torque on the rotor {mr[-1]:.5g} N m against the "
               f"drive -{T:.5g} ({balance:.3%}, tolerance 0.5%)")
    err = w[-1] / OMEGA_REF - 1.0
    ok &= line(abs(err) <= 0.10, f"{tag}: spin {w[-1]:.5g} rad/s against Couette {OMEGA_REF:.5g} "
               f"({err:+.2%}, tolerance 10%)")
    print(f"INFO  {tag}: fluid torque on the stator {ms[-1]:.5g} N m ({ms[-1] / T - 1.0:+.2%} of "
          "the drive: what the forcing band passes to the fluid outside the stator)")
    return ok, h, w[-1], (t, w, mr, ms, tag)


def plot(path, runs):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("INFO  no matplotlib: no plot")
        return
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10.0, 4.0))
    for t, w, mr, ms, tag in runs:
        a1.plot(t, w, lw=1.2, label=f"pstac, {tag}")
        a2.plot(t, [-m / T for m in mr], lw=1.2, label=f"on the rotor (-), {tag}")
        a2.plot(t, [m / T for m in ms], lw=1.0, ls="--", label=f"on the stator, {tag}")
    a1.axhline(OMEGA_REF, color="k", lw=0.8, ls=":", label="circular Couette flow")
    a1.set_xlabel("time (s)")
    a1.set_ylabel("rotor spin (rad/s)")
    a1.set_title("torque-driven rotor in a viscous annulus")
    a1.legend(loc="lower right", fontsize=8)
    a2.axhline(1.0, color="k", lw=0.8, ls=":")
    a2.set_xlabel("time (s)")
    a2.set_ylabel("fluid torque / drive torque")
    a2.set_ylim(0.0, 1.3)
    a2.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"INFO  plot {path}")


def main():
    out, runs = sys.argv[1], sys.argv[2:]
    print(f"INFO  Couette: omega = {OMEGA_REF:.5g} rad/s for a drive of {T:.4g} N m")
    ok, results, curves = True, [], []
    for run in runs:
        good, h, w, curve = judge_run(run)
        ok &= good
        results.append((h, w))
        curves.append(curve)
    if len(results) == 2:
        (hc, wc), (hf, wf) = sorted(results, reverse=True)
        ec, ef = abs(wc / OMEGA_REF - 1.0), abs(wf / OMEGA_REF - 1.0)
        ok &= line(ef < ec, f"refinement: error {ef:.2%} with cells of {hf * 1e3:.3g} mm against "
                   f"{ec:.2%} with {hc * 1e3:.3g} mm")
        w0 = (wf * hc - wc * hf) / (hc - hf)
        e0 = w0 / OMEGA_REF - 1.0
        ok &= line(abs(e0) <= 0.03, f"first-order extrapolation to zero cell width: {w0:.5g} "
                   f"rad/s ({e0:+.2%}, tolerance 3%)")
    ranks = os.environ.get("PSTAC_ROTOR_RANKS", "").split()
    if ranks:
        ref = series(ranks[1])[1]  # 2 ranks
        for run, n in ((ranks[0], 1), (ranks[2], 4)):
            w = series(run)[1]
            diff = (max(abs(a - b) for a, b in zip(w, ref)) / abs(ref[-1])
                    if len(w) == len(ref) else float("inf"))
            ok &= line(diff <= 1e-9, f"{n} rank{'s' if n > 1 else ''} against 2: largest spin "
                       f"difference over the first 0.1 s {diff:.2e} of the spin (tolerance 1e-9)")
    plot(out, curves)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
