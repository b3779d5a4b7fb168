#!/usr/bin/python3
"""The pressure drop through a fixed bed against Ergun's equation (unresolved CFD-DEM).

Physics: the case of config/coupled/fixed-bed.ini (constants below are that file's): fluid of
1000 kg/m3 and 10 mPa.s pushed up at a superficial velocity U = 1 mm/s through a fixed
hexagonal lattice of 1 mm spheres 10 % apart (solid fraction (pi / (3 sqrt 2)) / 1.1^3, fluid
fraction eps = 0.4437; the lattice is seamless across the periodic sides), particle Reynolds
number 0.1, no gravity. In model A a uniform bed's pressure gradient balances the drag:
eps dp/dz = n F(U / eps, eps), n = (1 - eps) / V_p.
Reference: Ergun (1952),
    dp/dz = 150 mu U (1 - eps)^2 / (eps^3 d^2) + 1.75 rho U^2 (1 - eps) / (eps^3 d),
which the Gidaspow law holds exactly below eps = 0.8; with the Di Felice law, the bed relation
of that law (which lies 13 % below Ergun at this eps and Re).
Judged in the bed's core (probes at z = 15 and 25 mm, more than a cell from the bed's ends,
which the deposition kernel smears over a cell): within 3 % of the reference; the tolerance
covers the cells' solid fractions varying with the lattice's phase against the cells (0.54 to
0.58). The whole bed's drop (probes below and above it) is reported: the smeared ends lower it.
Usage: check_ergun.py WORK_DIR [PLOT.png]
"""
import csv
import glob
import json
import math
import os
import sys

D, RHO, MU, U, GAP = 1e-3, 1000.0, 0.01, 1e-3, 0.1
Z_LOW, Z_HIGH = 15e-3, 25e-3
EPS = 1.0 - math.pi / (3.0 * math.sqrt(2.0)) / (1.0 + GAP) ** 3
VP = math.pi * D ** 3 / 6.0


def ergun(eps):
    return (150.0 * MU * U * (1 - eps) ** 2 / (eps ** 3 * D * D) +
            1.75 * RHO * U * U * (1 - eps) / (eps ** 3 * D))


def di_felice(eps):
    s = U / eps
    re = RHO * eps * D * s / MU
    chi = 3.7 - 0.65 * math.exp(-0.5 * (1.5 - math.log10(re)) ** 2)
    f = 0.125 * math.pi * MU * D * eps ** (1 - chi) * (0.63 * math.sqrt(re) + 4.8) ** 2 * s
    return (1 - eps) / VP * f / eps


def last_row(run):
    with open(os.path.join(run, "coupling.csv")) as f:
        return {k.split(" [")[0]: float(v) for k, v in list(csv.DictReader(f))[-1].items()}


def profile(run):
    """Cross-section mean pressure against z from the last fluid snapshot (h5py), or None."""
    try:
        import h5py
    except ImportError:
        return None
    f = max(glob.glob(os.path.join(run, "snapshots", "fluid_*.h5")), key=os.path.getmtime)
    with h5py.File(f) as h:
        p, x, y, z = h["pressure"][...], h["x"][...], h["y"][...], h["z"][...]
    nx, ny, nz = len(x) - 1, len(y) - 1, len(z) - 1
    zc = [0.5 * (z[k] + z[k + 1]) for k in range(nz)]
    mean = [sum(p[i + nx * (j + ny * k)] for i in range(nx) for j in range(ny)) / (nx * ny)
            for k in range(nz)]
    return zc, mean


def main():
    work = sys.argv[1]
    ok = True
    refs = {"gidaspow": ("Ergun", ergun(EPS)), "di_felice": ("the Di Felice bed relation",
                                                             di_felice(EPS))}
    print(f"INFO  fluid fraction {EPS:.4f}, Ergun {ergun(EPS):.1f} Pa/m, Di Felice's bed "
          f"relation {di_felice(EPS):.1f} Pa/m ({di_felice(EPS) / ergun(EPS) - 1:+.1%})")
    runs = {}
    for law, (name, ref) in refs.items():
        run = os.path.join(work, law)
        r = last_row(run)
        runs[law] = run
        grad = (r["p_core_low"] - r["p_core_high"]) / (Z_HIGH - Z_LOW)
        err = grad / ref - 1.0
        good = abs(err) <= 0.03
        ok &= good
        print(f"{'PASS' if good else 'FAIL'}  {law}: core pressure gradient {grad:.1f} Pa/m "
              f"against {name} {ref:.1f} Pa/m ({err:+.2%}, tolerance 3%)")
        n = json.load(open(os.path.join(run, "summary.json"))).get("particles")
        whole = r["p_below"] - r["p_above"]
        length = 22 * D * (1 + GAP) * math.sqrt(2.0 / 3.0)
        print(f"INFO  {law}: {n} particles; the whole bed's drop {whole:.2f} Pa against "
              f"{ref * length:.2f} Pa for its {length * 1e3:.2f} mm ({whole / (ref * length) - 1:+.1%}: "
              f"the kernel smears the bed's ends); drag relaxation rate {r['max_drag_rate']:.0f} 1/s")
    if len(sys.argv) > 2:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("INFO  no matplotlib: no plot")
            sys.exit(0 if ok else 1)
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for law, mark in (("gidaspow", "o"), ("di_felice", "s")):
            prof = profile(runs[law])
            if prof:
                ax.plot([p for p in prof[1]], [z * 1e3 for z in prof[0]], mark, mfc="none",
                        label=f"pstac, {law.replace('_', ' ')} drag")
        length = 22 * D * (1 + GAP) * math.sqrt(2.0 / 3.0)
        z0, z1 = 10e-3, 10e-3 + length
        prof = profile(runs["gidaspow"])
        if prof:
            top = min(prof[1])
            for name, g, style in (("Ergun", ergun(EPS), "k-"),
                                   ("Di Felice bed relation", di_felice(EPS), "k--")):
                ax.plot([top + g * (z1 - z0), top + g * (z1 - z0), top, top],
                        [0, z0 * 1e3, z1 * 1e3, 40], style, lw=1, label=name)
        ax.axhspan(z0 * 1e3, z1 * 1e3, color="0.9", zorder=0)
        ax.set_xlabel("pressure (Pa), cross-section mean")
        ax.set_ylabel("z (mm)")
        ax.set_title("fixed bed of 1 mm spheres, eps 0.444, Re 0.1")
        ax.legend(loc="upper right", fontsize=8)
        fig.tight_layout()
        fig.savefig(sys.argv[2], dpi=120)
        print(f"INFO  plot {sys.argv[2]}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
