#!/usr/bin/python3
"""Plot validate_chung_ooi's curves against the Chung & Ooi (2011) digitised references.

Usage: /usr/bin/python3 scripts/plot_chung_ooi.py DIR [--out PNG_DIR]

DIR is the directory given to `validate_chung_ooi --out DIR` (under ctest:
build/validation/chung_ooi/curves). Writes, into PNG_DIR (default DIR):
  test4_<material>.png  tangential restitution, final angular velocity and contact-point
                        rebound angle vs incident angle: simulation, rigid-body theory and
                        the digitised paper curve
  test1_test2_force.png force vs time and force vs overlap of the elastic normal impacts
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    """CSV with a header row -> dict of column name -> array; None when the file is absent."""
    if not os.path.exists(path):
        return None
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def plot_test4(directory, out_dir, material):
    sim = read(os.path.join(directory, f"test4_{material}_sim.csv"))
    micro_path = os.path.join(directory, f"test4_microslip_{material}_sim.csv")
    micro = read(micro_path) if os.path.exists(micro_path) else None
    if sim is None:
        return None
    panels = [
        ("e_t", "e_t_rigid", "e_t", "tangential restitution $v_t'/v_t$"),
        ("omega_rad_s", "omega_rigid", "omega", "final angular velocity (rad/s)"),
        ("rebound_deg", "rebound_rigid", "rebound", "contact-point rebound angle (deg)"),
    ]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for ax, (col, rigid, ref_name, label) in zip(axes, panels):
        ax.plot(sim["angle_deg"], sim[col], "-", color="C0", label="pstac Hertz + Mindlin")
        if micro is not None:
            ax.plot(micro["angle_deg"], micro[col], "-", color="C2", lw=1,
                    label="pstac Hertz + micro-slip")
        ax.plot(sim["angle_deg"], sim[rigid], "--", color="0.5", lw=1,
                label="rigid body (slide / roll limits)")
        ref = read(os.path.join(directory, f"test4_{material}_ref_{ref_name}.csv"))
        if ref is not None:
            names = list(ref)
            ax.plot(ref[names[0]], ref[names[1]], "o", mfc="none", color="C3",
                    label="Chung & Ooi 2011 (digitised)")
        ax.axvspan(35, 90, color="C2", alpha=0.06, lw=0)
        ax.set_xlabel("incident angle (deg)")
        ax.set_ylabel(label)
        ax.set_xlim(0, 90)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="lower right")
    fig.suptitle(f"C&O test 4, {material.replace('_', ' ')}: oblique impact on a rigid plane "
                 "(shaded: sliding regime, checked at 0.5 %)")
    fig.tight_layout()
    path = os.path.join(out_dir, f"test4_{material}.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_force(directory, out_dir):
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    found = False
    for row, (tag, title) in enumerate([("test1", "test 1: two glass spheres"),
                                        ("test2", "test 2: Al alloy sphere on rigid plane")]):
        for col, (kind, xlabel) in enumerate([("time", "time (us)"), ("overlap", "overlap (um)")]):
            ax = axes[row][col]
            sim = read(os.path.join(directory, f"{tag}_force_vs_{kind}_sim.csv"))
            ref = read(os.path.join(directory, f"{tag}_force_vs_{kind}_ref.csv"))
            if sim is not None:
                found = True
                names = list(sim)
                ax.plot(sim[names[0]], sim[names[1]], "-", label="pstac Hertz")
            if ref is not None:
                names = list(ref)
                ax.plot(ref[names[0]], ref[names[1]], "o", mfc="none", color="C3",
                        label="Chung & Ooi 2011 (digitised)")
            ax.set_xlabel(xlabel)
            ax.set_ylabel("normal force (kN)")
            ax.set_title(title, fontsize=10)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    if not found:
        plt.close(fig)
        return None
    fig.tight_layout()
    path = os.path.join(out_dir, "test1_test2_force.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", help="the validator's --out directory")
    parser.add_argument("--out", help="where to write the PNGs (default: the directory)")
    args = parser.parse_args()
    out_dir = args.out or args.directory
    os.makedirs(out_dir, exist_ok=True)
    written = [p for p in (plot_test4(args.directory, out_dir, "al_oxide"),
                           plot_test4(args.directory, out_dir, "al_alloy"),
                           plot_force(args.directory, out_dir)) if p]
    if not written:
        print(f"no validate_chung_ooi CSVs in {args.directory}", file=sys.stderr)
        return 1
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
