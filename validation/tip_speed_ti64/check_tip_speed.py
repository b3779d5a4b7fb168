#!/usr/bin/python3
"""Checks the tip-speed trend of the reduced Ti-6Al-4V rheometer runs in WORK_DIR
(seedS-vV/summary.json, one directory per fill seed S and tip speed V in mm/s).

Expected direction: the flow energy falls as the tip speed falls (E(100) > E(70) > E(40)).
The thesis' text does not state the direction (the energies of cases 2B-2D are only in its
figures 6.9b and 6.11); the expectation is the model's: the contact law is a linear spring,
a velocity-proportional dashpot and a rate-independent Coulomb slider, with no cohesion and no
air, so the only rate-dependent stresses (dashpot and particle inertia) grow with the blade
speed while the frictional part does not change (docs/calibration.md).

Each fill (seed) is run at every speed, so a fill's energies are compared with each other
(the fill is the same for all speeds of a seed). Passes when, for every seed, the energy
falls monotonically with the tip speed, and the mean relative drop from the fastest to the
slowest speed exceeds three times the scatter of that drop between seeds (so that the effect
is not round-off or fill noise). Prints one PASS/FAIL line per quantity.
Usage: check_tip_speed.py WORK_DIR"""
import json
import re
import statistics
import sys
from pathlib import Path


def main():
    work = Path(sys.argv[1])
    runs = {}
    for d in sorted(work.glob("seed*-v*")):
        m = re.fullmatch(r"seed(\d+)-v(\d+)", d.name)
        s = json.loads((d / "summary.json").read_text())
        runs.setdefault(int(m[1]), {})[int(m[2])] = s
    fails = 0

    def report(ok, what):
        nonlocal fails
        print(("PASS  " if ok else "FAIL  ") + what)
        fails += 0 if ok else 1

    drops = []
    for seed, by_v in sorted(runs.items()):
        speeds = sorted(by_v, reverse=True)
        e = [by_v[v]["flow_energy_J"] for v in speeds]
        walls = [by_v[v]["wall_time_s"] for v in speeds]
        desc = ", ".join(f"{v} mm/s: {x*1e3:.4g} mJ ({w:.0f} s)" for v, x, w in
                         zip(speeds, e, walls))
        mono = all(a > b for a, b in zip(e, e[1:]))
        report(mono and len(e) >= 2, f"seed {seed}: energy falls with tip speed: {desc}")
        drops.append(1.0 - e[-1] / e[0])
    if len(drops) >= 2:
        mean, sd = statistics.mean(drops), statistics.stdev(drops)
        report(mean > 3.0 * sd and mean > 0,
               f"drop from fastest to slowest speed {100*mean:.1f} % (seeds: "
               + ", ".join(f"{100*x:.1f} %" for x in drops)
               + f"), scatter between seeds {100*sd:.2f} %: effect > 3 x scatter")
    else:
        report(False, "need at least 2 seeds to compare the effect with the noise")
    sys.exit(1 if fails else 0)


if __name__ == "__main__":
    main()
