#!/usr/bin/python3
"""The onset of fluidisation of a small bed against Ergun (unresolved CFD-DEM, two-way).

Physics: the case of config/coupled/fluidised-bed.ini (constants below are that file's): glass
beads of 1 mm (2500 kg/m3) settle dry onto the column's floor, then a fluid of 1000 kg/m3 and
10 mPa.s enters through the floor at a superficial velocity U (the floor is the inflow face: a
bed resting on an interior plate would have its bottom layer smeared below the plate by the
deposition kernel and left on the plate). The column is periodic across (no wall friction).
A packed bed's pressure drop grows with U as Ergun's equation; once it reaches the bed's
buoyant weight per area, W'/A = N V_p (rho_p - rho_f) g / A, the fluid carries the bed and the
drop stays there. Ergun's minimum fluidisation velocity solves
    150 mu U (1 - eps) / (eps^3 d^2) + 1.75 rho_f U^2 / (eps^3 d) = (rho_p - rho_f) g,
with eps the packed bed's mean fluid fraction, eps = 1 - N V_p / (A H), H the height of the bed's
surface (where the beads' exact volume fraction, sliced from the particle snapshot at the
flow's start, falls to half the core's): the correlation's definition, as an experiment reads
it off the bed. The core's fluid fraction in the fluid's own field (the first fluid snapshot)
is the reference of the local check below (Ergun's U_mf with it is printed too).
Reference: Ergun (1952); the textbook fluidisation curve (e.g. Kunii & Levenspiel 1991, ch. 3).
Judged (tolerances from what limits each, not from the results):
  - packed (U at most half Ergun's U_mf): the core's pressure gradient (probes 5 and 11 mm, more
    than a cell inside the bed) against Ergun with the core's fluid fraction, within 5 %: the
    fixed lattice bed meets 3 %; a random bed's cells scatter in solid fraction (sd printed);
  - fluidised (U at least twice U_mf): the bed's drop against W'/A within 3 %: the fluid then
    carries the whole buoyant weight (momentum exchanged exactly), less what still rests on the
    floor and the bed's acceleration;
  - the onset: U_mf of pstac (the packed runs' line through the origin, Delta p / U, meeting
    W'/A) against Ergun's within 15 %: the bed's top is smeared over a cell by the kernel, which
    lowers the whole bed's drag (the fixed bed's two smeared ends: -14 %), and U_mf moves with
    eps^3 / (1 - eps) (9 % per 0.01 of eps).
    (First written with the core's eps as the onset's reference, this check gave +16.9 % and
    failed; the correlation is defined with the bed's mean voidage, which it now uses.)
The drop under the bed is read on the inflow face, extrapolated linearly from the first two
cell centres (probes bottom_1, bottom_2), and the fluid's hydrostatic head is subtracted.
Usage: check_fluidisation.py WORK_DIR [PLOT.png]; WORK_DIR holds one run per U, named u<U in
mm/s> (run_fluidisation.sh).
"""
import csv
import glob
import json
import math
import os
import sys

D, RHO_P, RHO_F, MU, G = 1e-3, 2500.0, 1000.0, 0.01, 9.81
AREA = 8e-3 * 8e-3
Z_BOTTOM = (1e-3, 3e-3)  # the first two cell centres
Z_CORE = (5e-3, 11e-3)
Z_ABOVE = 30e-3
CORE_CELLS = (4e-3, 10e-3)  # centres of the core cells whose solid fraction gives eps
AVERAGE_FROM = 0.2  # s: the flow starts at 0.15 s; its start-up is over by then
VP = math.pi * D ** 3 / 6.0


def ergun_gradient(eps, u):
    return (150.0 * MU * u * (1 - eps) ** 2 / (eps ** 3 * D * D) +
            1.75 * RHO_F * u * u * (1 - eps) / (eps ** 3 * D))


def ergun_umf(eps):
    """Root of Ergun's gradient = (1 - eps)(rho_p - rho_f) g, per unit solid fraction."""
    a = 1.75 * RHO_F / (eps ** 3 * D)
    b = 150.0 * MU * (1 - eps) / (eps ** 3 * D * D)
    c = -(RHO_P - RHO_F) * G
    return (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)


def series(run):
    with open(os.path.join(run, "coupling.csv")) as f:
        rows = list(csv.DictReader(f))
    return [{k.split(" [")[0]: float(v) for k, v in r.items()} for r in rows]


def mean(xs):
    return sum(xs) / len(xs)


def bed_drop(rows):
    """Time-mean drop across the bed (Pa), the hydrostatic head removed, and the core's
    gradient (Pa/m), over the rows from AVERAGE_FROM."""
    late = [r for r in rows if r["time"] >= AVERAGE_FROM]
    drops, grads = [], []
    for r in late:
        p1, p2 = r["p_bottom_1"], r["p_bottom_2"]
        p_floor = p1 - (p2 - p1) * Z_BOTTOM[0] / (Z_BOTTOM[1] - Z_BOTTOM[0])
        drops.append(p_floor - r["p_above"] - RHO_F * G * Z_ABOVE)
        grads.append((r["p_core_low"] - r["p_core_high"]) / (Z_CORE[1] - Z_CORE[0]) - RHO_F * G)
    return mean(drops), mean(grads)


def packed_bed(run):
    """Core fluid fraction, the sd of its cells' solid fractions and the cross-section profile
    (z, solid fraction) when the flow starts (the first fluid snapshot)."""
    import h5py
    first = sorted(glob.glob(os.path.join(run, "snapshots", "fluid_*.h5")))[0]
    with h5py.File(first) as h:
        s, z = h["solid_fraction"][...], h["z"][...]
    nz = len(z) - 1
    per = len(s) // nz
    zc = [0.5 * (z[k] + z[k + 1]) for k in range(nz)]
    layers = [list(s[k * per:(k + 1) * per]) for k in range(nz)]
    core = [v for k in range(nz) if CORE_CELLS[0] < zc[k] < CORE_CELLS[1] for v in layers[k]]
    m = mean(core)
    sd = math.sqrt(mean([(v - m) ** 2 for v in core]))
    return 1.0 - m, sd, zc, [mean(l) for l in layers]


def bed_surface(run, t_start):
    """Mean fluid fraction 1 - N V_p / (A H) and surface height H of the beads in the particle
    snapshot nearest t_start: H where the exact volume fraction (spheres sliced into 50 um
    layers) falls to half its mean between the CORE_CELLS heights."""
    import h5py
    import numpy as np
    best = None
    for f in glob.glob(os.path.join(run, "snapshots", "particles_*.h5")):
        with h5py.File(f) as h:
            t = float(h.attrs["time"])
            if best is None or abs(t - t_start) < abs(best[0] - t_start):
                best = (t, h["position"][:, 2], h["radius"][...])
    _, z, r = best
    edges = np.arange(0.0, 40e-3 + 1e-9, 50e-6)

    def below(t):  # volume of each sphere below height t
        s = np.clip(t, z - r, z + r) - z
        return math.pi * (r * r * s - s ** 3 / 3.0 + 2.0 * r ** 3 / 3.0)

    vol = np.array([below(b).sum() - below(a).sum() for a, b in zip(edges[:-1], edges[1:])])
    frac = vol / (AREA * np.diff(edges))
    mid = 0.5 * (edges[1:] + edges[:-1])
    core = frac[(mid > CORE_CELLS[0]) & (mid < CORE_CELLS[1])].mean()
    top = mid[np.nonzero(frac > 0.5 * core)[0].max()]
    return 1.0 - len(z) * VP / (AREA * top), top, (list(mid), list(frac))


def main():
    work = sys.argv[1]
    runs = sorted(glob.glob(os.path.join(work, "u*")), key=lambda p: float(p.split("u")[-1]))
    if not runs:
        print(f"FAIL  no runs in {work}")
        sys.exit(1)
    ok = True
    eps, sd, zc, profile = packed_bed(runs[0])
    summary = json.load(open(os.path.join(runs[0], "summary.json")))
    n = summary["particles"]
    eps_bed, height, exact = bed_surface(runs[0], summary["coupling"]["start_time_s"])
    umf = ergun_umf(eps_bed)
    weight = n * VP * (RHO_P - RHO_F) * G / AREA
    print(f"INFO  {n} beads, buoyant weight per area W'/A {weight:.2f} Pa; bed surface at "
          f"{height * 1e3:.2f} mm, mean fluid fraction {eps_bed:.4f}: Ergun's U_mf "
          f"{umf * 1e3:.3f} mm/s (Re_mf {RHO_F * umf * D / MU:.3f}); the core's fluid fraction "
          f"{eps:.4f} (cells' solid fraction sd {sd:.3f}), Ergun's U_mf with it "
          f"{ergun_umf(eps) * 1e3:.3f} mm/s")
    points = []
    for run in runs:
        u = float(run.split("u")[-1]) * 1e-3
        rows = series(run)
        drop, grad = bed_drop(rows)
        e, _, _, _ = packed_bed(run)
        if abs(e - eps) > 1e-9:
            print(f"FAIL  {run}: the bed at the flow's start differs between runs "
                  f"(eps {e:.6f} against {eps:.6f}): the runs must share the dry settling")
            ok = False
        points.append((u, drop, grad, rows[-1]["particle_velocity_z"]))
        print(f"INFO  U {u * 1e3:.2f} mm/s ({u / umf:.2f} U_mf): bed drop {drop:.2f} Pa "
              f"({drop / weight:.3f} W'/A), core gradient {grad:.0f} Pa/m, Ergun "
              f"{ergun_gradient(eps, u):.0f} Pa/m, mean bead velocity "
              f"{rows[-1]['particle_velocity_z'] * 1e3:+.3f} mm/s at the end")
    packed = [p for p in points if p[0] <= 0.5 * umf]
    fluid = [p for p in points if p[0] >= 2.0 * umf]
    if not packed or not fluid:
        print("FAIL  the sweep needs runs at U <= U_mf / 2 and U >= 2 U_mf")
        sys.exit(1)
    for u, drop, grad, _ in packed:
        ref = ergun_gradient(eps, u)
        err = grad / ref - 1.0
        good = abs(err) <= 0.05
        ok &= good
        whole = ergun_gradient(eps_bed, u) * height
        print(f"{'PASS' if good else 'FAIL'}  packed, U {u * 1e3:.2f} mm/s: core gradient "
              f"{grad:.0f} Pa/m against Ergun {ref:.0f} Pa/m ({err:+.2%}, tolerance 5%); whole "
              f"bed {drop:.2f} Pa against Ergun over its {height * 1e3:.1f} mm {whole:.2f} Pa "
              f"({drop / whole - 1:+.1%}: the smeared top)")
    for u, drop, _, _ in fluid:
        err = drop / weight - 1.0
        good = abs(err) <= 0.03
        ok &= good
        print(f"{'PASS' if good else 'FAIL'}  fluidised, U {u * 1e3:.2f} mm/s: bed drop "
              f"{drop:.2f} Pa against W'/A {weight:.2f} Pa ({err:+.2%}, tolerance 3%)")
    slope = mean([drop / u for u, drop, _, _ in packed])
    umf_pstac = weight / slope
    err = umf_pstac / umf - 1.0
    good = abs(err) <= 0.15
    ok &= good
    print(f"{'PASS' if good else 'FAIL'}  onset: U_mf {umf_pstac * 1e3:.3f} mm/s (the packed "
          f"line meeting W'/A) against Ergun's {umf * 1e3:.3f} mm/s ({err:+.1%}, tolerance 15%)")
    if len(sys.argv) > 2:
        plot(sys.argv[2], points, weight, umf, umf_pstac, slope, eps_bed, zc, profile, exact,
             height)
    sys.exit(0 if ok else 1)


def plot(path, points, weight, umf, umf_pstac, slope, eps, zc, profile, exact, height):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("INFO  no matplotlib: no plot")
        return
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(9.6, 4.2), gridspec_kw={"width_ratios": [2, 1]})
    top = max(p[0] for p in points) * 1.1
    us = [top * i / 200 for i in range(201)]
    ax.plot([u * 1e3 for u in us], [min(ergun_gradient(eps, u) / ergun_gradient(eps, umf), 1.0)
                                    for u in us], "k-", lw=1,
            label=f"Ergun (eps {eps:.3f}) and W'/A")
    ax.plot([u * 1e3 for u in us], [min(slope * u / weight, 1.0) for u in us], "k--", lw=1,
            label="pstac's packed line and W'/A")
    ax.plot([p[0] * 1e3 for p in points], [p[1] / weight for p in points], "o", mfc="none",
            label="pstac, bed drop")
    ax.axvline(umf * 1e3, color="0.6", lw=0.8)
    ax.axvline(umf_pstac * 1e3, color="0.6", lw=0.8, ls="--")
    ax.text(umf * 1e3, 0.05, " U_mf Ergun", fontsize=8, color="0.4")
    ax.text(umf_pstac * 1e3, 0.15, " U_mf pstac", fontsize=8, color="0.4")
    ax.set_xlabel("superficial velocity U (mm/s)")
    ax.set_ylabel("bed pressure drop / (W'/A)")
    ax.set_ylim(0, 1.2)
    ax.set_title("onset of fluidisation: 1 mm glass beads, 10 mPa.s")
    ax.legend(loc="lower right", fontsize=8)
    bx.plot(exact[1], [z * 1e3 for z in exact[0]], "-", color="0.7", lw=0.8,
            label="beads (exact)")
    bx.plot(profile, [z * 1e3 for z in zc], "s-", ms=3, label="fluid cells")
    bx.axhline(height * 1e3, color="k", lw=0.8, ls=":", label="bed surface")
    bx.legend(loc="upper right", fontsize=7)
    bx.set_xlabel("solid fraction (cross-section mean)")
    bx.set_ylabel("z (mm)")
    bx.set_ylim(0, 20)
    bx.set_title("packed bed, flow start", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"INFO  plot {path}")


if __name__ == "__main__":
    main()
