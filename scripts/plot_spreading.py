#!/usr/bin/python3
"""Plots a spreading run: the profilometer's height maps before and after the pass
(spreading_heightmap.png), a side view of the spread layer and the heap (spreading_side.png),
and the spreader's force and torque during the pass (spreading_force.png).
Usage: plot_spreading.py RUN_DIR"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def read_map(path):
    data = np.genfromtxt(path, delimiter=",", skip_header=1, names=True)
    xs, ys = np.unique(data["x"]), np.unique(data["y"])
    z = np.full((len(ys), len(xs)), np.nan)
    z[np.searchsorted(ys, data["y"]), np.searchsorted(xs, data["x"])] = data["z"]
    return xs, ys, z


def heightmaps(d, summary):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    maps = [read_map(os.path.join(d, f"heightmap_{w}.csv")) for w in ("before", "after")]
    lo = min(np.nanmin(m[2]) for m in maps) * 1e6
    hi = max(np.nanmax(m[2]) for m in maps) * 1e6
    for ax, (xs, ys, z), title in zip(axes, maps, ("before the pass", "after the pass")):
        im = ax.imshow(z * 1e6, origin="lower", vmin=lo, vmax=hi, cmap="viridis", aspect="equal",
                       extent=[xs[0] * 1e3, xs[-1] * 1e3, ys[0] * 1e3, ys[-1] * 1e3])
        ax.set_title(f"top surface {title}")
        ax.set_xlabel("x (spreading direction) [mm]")
    axes[0].set_ylabel("y [mm]")
    fig.colorbar(im, ax=axes, label="height [µm]")
    L = summary["layer"]
    fig.suptitle(f"thk {L['thk_avg_m'] * 1e6:.0f} µm, Rq {L['roughness_m'] * 1e6:.0f} µm, "
                 f"porosity {L['porosity'] * 100:.1f} %, coverage {L['coverage'] * 100:.0f} %")
    fig.savefig(os.path.join(d, "spreading_heightmap.png"), dpi=130)
    plt.close(fig)


def side_view(d, summary):
    p = np.genfromtxt(os.path.join(d, "layer_particles.csv"), delimiter=",", skip_header=1,
                      names=True)
    fig, ax = plt.subplots(figsize=(11, 3.2))
    order = np.argsort(p["y"])  # nearer particles (small y) drawn last, on top
    sc = ax.scatter(p["x"][order] * 1e3, p["z"][order] * 1e3, c=p["speed"][order] * 1e3, s=4,
                    cmap="plasma", vmin=0)
    fig.colorbar(sc, ax=ax, label="speed [mm/s]")
    region = summary["layer"]["sample_region_m"]
    ax.axvspan(region[0] * 1e3, region[1] * 1e3, color="0.85", zorder=-1,
               label="sampling region")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_title(f"{summary['spreading']['spreader']} at "
                 f"{summary['spreading']['speed_m_per_s'] * 1e3:.0f} mm/s, ω "
                 f"{summary['spreading']['omega_rad_per_s']:.3g} rad/s: side view at the end")
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "spreading_side.png"), dpi=130)
    plt.close(fig)


def force(d, summary):
    rows = list(csv.reader(open(os.path.join(d, "timeseries.csv"))))
    head, data = rows[0], np.array([[float(v) for v in r] for r in rows[1:]])
    col = {h.split(" [")[0]: k for k, h in enumerate(head)}
    t = data[:, 0]
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    for c in ("fx", "fz"):
        a.plot(t, data[:, col[f"mesh_spreader_{c}"]] * 1e3, label=f"spreader {c}")
    a.set_ylabel("force on the spreader [mN]")
    a.legend()
    b.plot(t, data[:, col["mesh_spreader_ty"]] * 1e6, label="torque about y")
    b.set_ylabel("torque [µN m]")
    b.set_xlabel("time [s]")
    s = summary["spreading"]
    for ax in (a, b):
        ax.axvspan(s["pass_start_s"], s["pass_end_s"], color="0.9", zorder=-1)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "spreading_force.png"), dpi=130)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    summary = json.load(open(os.path.join(d, "summary.json")))
    heightmaps(d, summary)
    side_view(d, summary)
    force(d, summary)
    print(f"plot_spreading: wrote spreading_heightmap.png, spreading_side.png and "
          f"spreading_force.png in {d}")


if __name__ == "__main__":
    main()
