#!/usr/bin/python3
"""Plots a rheometer run: blade force and torque, energy gradient dE/dh (eq. 6.5) with its line
fit, and cumulative flow energy against blade height (as thesis figure 6.9), with measured
data overlaid when the run names a measured file (or one is given).
Usage: plot_rheometer.py RUN_DIR [MEASURED.csv]  (writes RUN_DIR/rheometer.png)."""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

UNITS = {"mm": 1e-3, "m": 1.0, "mJ": 1e-3, "J": 1.0, "N": 1.0, "mN": 1e-3, "N m": 1.0,
         "mN m": 1e-3, "mJ/mm": 1.0, "J/m": 1.0}


def read_csv(path):
    """Columns by name, in SI, and the '# key: value' metadata of a measured-data file."""
    meta, header, rows = {}, None, []
    for line in open(path):
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            if header is None and ":" in s:
                k, v = s[1:].split(":", 1)
                meta[k.strip()] = v.strip()
            continue
        if header is None:
            header = [h.strip() for h in s.split(",")]
            continue
        rows.append([float(v) for v in s.split("#")[0].split(",")])
    data = np.array(rows, ndmin=2)
    cols = {}
    for i, h in enumerate(header):
        name, unit = h.split(" [")[0], h.split("[")[1].rstrip("]") if "[" in h else ""
        cols[name] = data[:, i] * UNITS.get(unit, 1.0)
    return cols, meta


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    run = Path(sys.argv[1])
    s = json.loads((run / "summary.json").read_text())
    c, _ = read_csv(run / "rheometer.csv")
    measured = sys.argv[2] if len(sys.argv) == 3 else s.get("measured_file")
    h = c["height"] * 1e3
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 4.5))
    a1.plot(c["force"], h, "b-", lw=1, label="force F [N]")
    a1.set_xlabel("force F [N]", color="b")
    a1.set_ylabel("blade height above the floor [mm]")
    a1t = a1.twiny()
    a1t.plot(c["torque"] * 1e3, h, "r-", lw=1)
    a1t.set_xlabel("torque T [mN m]", color="r")
    a2.plot(c["energy_gradient"], h, "k-", lw=1, label="dE/dh (eq. 6.5)")
    fit = s.get("energy_gradient_fit", {})
    if "slope_J_per_m2" in fit:
        hh = np.array([h.min(), h.max()]) * 1e-3
        g = fit["slope_J_per_m2"] * hh + fit["intercept_J_per_m"]
        a2.plot(g, hh * 1e3, "k--", lw=1, label="line fit")
    a2.set_xlabel("energy gradient dE/dh [mJ/mm] (= J/m)")
    a2.legend(fontsize=8)
    a3.plot(c["energy"] * 1e3, h, "b-", label="pstac")
    if measured and Path(measured).exists():
        m, meta = read_csv(measured)
        label = "measured" + (f" ({meta['replicates']} tests)" if "replicates" in meta else "")
        if "cumulative_energy_u" in m:
            a3.errorbar(m["cumulative_energy"] * 1e3, m["height"] * 1e3,
                        xerr=m["cumulative_energy_u"] * 1e3, fmt="ro", ms=3, label=label)
        else:
            a3.plot(m["cumulative_energy"] * 1e3, m["height"] * 1e3, "ro", ms=3, label=label)
    a3.set_xlabel("cumulative flow energy [mJ]")
    a3.legend(fontsize=8)
    for a in (a1, a2, a3):
        a.grid(alpha=0.3)
    fig.suptitle(f"rheometer: {s['particles']} particles, tip speed "
                 f"{s['blade']['tip_speed_m_per_s'] * 1e3:.0f} mm/s, flow energy "
                 f"{s['flow_energy_J'] * 1e3:.3g} mJ")
    fig.tight_layout()
    out = run / "rheometer.png"
    fig.savefig(out, dpi=120)
    print("wrote", out)


if __name__ == "__main__":
    main()
