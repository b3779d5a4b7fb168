#!/usr/bin/python3
"""Plot a virtual ASTM D5731 point-load test: load against platen displacement with the failure
point and the broken-bond count (left), and a side view of the core with the grains at the end
and the points where bonds broke, coloured by mode (right).

Usage: /usr/bin/python3 scripts/plot_point_load.py RUN_DIR [--out PNG]

RUN_DIR is the run directory of the test. Reads from it:
  load_displacement.csv  time, displacement, load (fixed platen, the load cell), load_moving,
                         platen_distance, bonds_intact, bonds_broken
  summary.json           point_load.* (failure load and displacement, D, I_s, sigma_c, failed,
                         loading, axis, centre); missing keys are left out of the figure
  fracture.csv           x, y, z, time, mode of each broken bond (may have no rows)
  grains_final.csv       x, y, z, radius of the grains at the end (optional)
Writes PNG (default RUN_DIR/point_load.png) and prints its path.
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

MODE_COLOURS = {"tension": "tab:red", "shear": "tab:blue"}


def read_table(path):
    """CSV with `#` comment lines, then a header, then rows -> dict of column -> list of strings;
    None when the file is absent. Read by hand: np.genfromtxt would take a comment line for the
    header, and fracture.csv has a text column."""
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(line for line in f
                                      if line.strip() and not line.lstrip().startswith("#"))]
    if not rows:
        return {}
    head = [h.strip() for h in rows[0]]
    cols = {h: [] for h in head}
    for r in rows[1:]:
        for h, v in zip(head, r):
            cols[h].append(v.strip())
    return cols


def numeric(cols, name):
    """One column as floats (nan where empty or unparsable); None when the column is absent."""
    if cols is None or name not in cols:
        return None
    out = np.full(len(cols[name]), np.nan)
    for k, v in enumerate(cols[name]):
        try:
            out[k] = float(v)
        except ValueError:
            pass
    return out


def flatten(obj, prefix=""):
    """Nested JSON objects -> one flat dict with dotted keys, so that {"point_load":
    {"ucs_Pa": ..}} and {"point_load.ucs_Pa": ..} are read the same way."""
    flat = {}
    for key, value in obj.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(flatten(value, name + "."))
        else:
            flat[name] = value
    return flat


def read_summary(run_dir):
    """The point_load.* entries of summary.json, without the prefix; {} when it is absent."""
    path = os.path.join(run_dir, "summary.json")
    if not os.path.exists(path):
        return {}
    try:
        with open(path) as f:
            flat = flatten(json.load(f))
    except (ValueError, AttributeError) as e:
        print(f"plot_point_load: ignoring unreadable {path}: {e}", file=sys.stderr)
        return {}
    return {k[len("point_load."):]: v for k, v in flat.items() if k.startswith("point_load.")}


def number(summary, key):
    """A numeric summary entry, or None when it is missing or not a finite number."""
    v = summary.get(key)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
        return None
    return float(v)


def vector(summary, key):
    """A 3-vector summary entry as an array, or None."""
    v = summary.get(key)
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        return None
    return a if a.shape == (3,) and np.all(np.isfinite(a)) else None


def view_basis(axis):
    """(horizontal, vertical) unit vectors of the side view: vertical along the loading axis,
    horizontal the coordinate axis most perpendicular to it, orthonormalised (Gram-Schmidt)."""
    a = axis / np.linalg.norm(axis)
    e = np.eye(3)[np.argmin(np.abs(a))]
    h = e - np.dot(e, a) * a
    return h / np.linalg.norm(h), a


def sig3(x):
    """x to 3 significant figures, written without an exponent where it is not needed
    (2480, not 2.48e+03)."""
    return f"{float(f'{x:.3g}'):g}"


def direction_name(d):
    """A unit vector's name for an axis label: "x", "-z" for a coordinate axis, else its
    components."""
    for k, c in enumerate("xyz"):
        if abs(abs(d[k]) - 1) < 1e-9:
            return c if d[k] > 0 else "-" + c
    return f"({d[0]:.2f}, {d[1]:.2f}, {d[2]:.2f})"


def failure_label(summary, peak_load):
    """The annotation at the failure point: P, I_s and sigma_c (3 significant figures)."""
    load = number(summary, "failure_load_N")
    if summary.get("failed") is False:
        return f"no failure: peak P = {sig3(load if load is not None else peak_load)} N"
    parts = [f"P = {sig3(load if load is not None else peak_load)} N"]
    i_s, ucs = number(summary, "strength_index_Pa"), number(summary, "ucs_Pa")
    if i_s is not None:
        parts.append(f"$I_s$ = {sig3(i_s / 1e6)} MPa")
    if ucs is not None:
        parts.append(f"$\\sigma_c$ = {sig3(ucs / 1e6)} MPa")
    return ", ".join(parts)


def plot_load(ax, curve, summary):
    disp = numeric(curve, "displacement") * 1e3
    load = numeric(curve, "load")
    lines = [ax.plot(disp, load, color="tab:blue", lw=1.6, label="fixed platen (load cell)")[0]]
    moving = numeric(curve, "load_moving")
    if moving is not None:
        lines += ax.plot(disp, moving, color="tab:cyan", lw=0.8, alpha=0.6, label="moving platen")
    # The failure point is the summary's; where it has none, the curve's peak stands in for it.
    peak = int(np.nanargmax(load)) if np.any(np.isfinite(load)) else None
    fx, fy = number(summary, "failure_displacement_m"), number(summary, "failure_load_N")
    fx = fx * 1e3 if fx is not None else (disp[peak] if peak is not None else None)
    fy = fy if fy is not None else (load[peak] if peak is not None else None)
    if fx is not None and fy is not None:
        failed = summary.get("failed") is not False
        lines += ax.plot([fx], [fy], "o" if failed else "^", ms=8, mfc="none", mew=1.8,
                         color="k", label="failure" if failed else "peak (no failure)")
        # Text above the point, leaning inwards where the point is near a side, so that it
        # stays inside the axes.
        x0, x1 = np.nanmin(disp), np.nanmax(disp)
        where = (fx - x0) / (x1 - x0) if x1 > x0 else 0.5
        ha = "left" if where < 0.3 else "right" if where > 0.7 else "center"
        ax.annotate(failure_label(summary, fy), (fx, fy), xytext=(0, 14),
                    textcoords="offset points", ha=ha, fontsize=9,
                    bbox=dict(boxstyle="round", fc="w", ec="0.6", alpha=0.9))
        ax.set_ylim(top=max(ax.get_ylim()[1], fy * 1.2))  # room for the annotation
    broken = numeric(curve, "bonds_broken")
    if broken is not None:
        twin = ax.twinx()
        lines += twin.plot(disp, broken, "--", color="tab:gray", lw=1.2, label="broken bonds")
        twin.set_ylabel("broken bonds")
        # Counts: whole-number ticks, and a sensible scale when no bond has broken.
        twin.set_ylim(0, max(1.0, np.nanmax(broken) * 1.05) if np.any(np.isfinite(broken))
                      else 1.0)
        twin.yaxis.get_major_locator().set_params(integer=True)
    ax.set_xlabel("displacement of the moving platen (mm)")
    ax.set_ylabel("load (N)")
    ax.grid(alpha=0.4)
    # Under the axes, where it can hide neither the curve nor the failure annotation.
    ax.legend(lines, [l.get_label() for l in lines], loc="upper center", fontsize=8, ncol=4,
              bbox_to_anchor=(0.5, -0.13), frameon=False)
    title = f"point load, {summary['loading']}" if isinstance(summary.get("loading"), str) \
        else "point load"
    d = number(summary, "platen_distance_m")
    ax.set_title(title + (f", D = {d * 1e3:.3g} mm" if d is not None else ""), fontsize=10)


def plot_side(ax, grains, fracture, summary):
    axis = vector(summary, "axis")
    h, v = view_basis(axis if axis is not None and np.linalg.norm(axis) > 0
                      else np.array([0.0, 0.0, 1.0]))
    gpos = None
    if grains and grains.get("x"):
        gpos = np.column_stack([numeric(grains, c) for c in "xyz"])
    fpos = np.zeros((0, 3))
    modes = np.array([], dtype=str)
    if fracture and fracture.get("x"):
        fpos = np.column_stack([numeric(fracture, c) for c in "xyz"])
        modes = np.array([m.lower() for m in fracture.get("mode", [""] * len(fpos))])
    # Coordinates about the core's centre; without one, about the middle of what is drawn.
    centre = vector(summary, "centre_m")
    if centre is None:
        pts = gpos if gpos is not None else fpos
        centre = np.nanmean(pts, axis=0) if len(pts) else np.zeros(3)
    lo, hi = np.array([np.inf, np.inf]), np.array([-np.inf, -np.inf])
    if gpos is not None:
        rel = gpos - centre
        uv = np.column_stack([rel @ h, rel @ v]) * 1e3
        r = numeric(grains, "radius") * 1e3
        # Far grains first, so the near side of the core is the one seen.
        order = np.argsort(-(rel @ np.cross(h, v)))
        uv, r = uv[order], r[order]
        ax.add_collection(EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy",
                                            offsets=uv, offset_transform=ax.transData,
                                            facecolors="0.85", edgecolors="0.6",
                                            linewidths=0.2, zorder=1))
        lo, hi = np.nanmin(uv - r[:, None], axis=0), np.nanmax(uv + r[:, None], axis=0)
    if len(fpos):
        rel = fpos - centre
        uv = np.column_stack([rel @ h, rel @ v]) * 1e3
        for mode, colour in MODE_COLOURS.items():
            sel = modes == mode
            if sel.any():
                ax.scatter(uv[sel, 0], uv[sel, 1], s=5, color=colour, zorder=3,
                           label=f"{mode} ({sel.sum()})")
        other = ~np.isin(modes, list(MODE_COLOURS))
        if other.any():
            ax.scatter(uv[other, 0], uv[other, 1], s=5, color="k", zorder=3,
                       label=f"other ({other.sum()})")
        lo, hi = np.minimum(lo, np.nanmin(uv, axis=0)), np.maximum(hi, np.nanmax(uv, axis=0))
        ax.legend(loc="upper right", fontsize=8, markerscale=2)
    if np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)):
        # A collection does not take part in autoscaling: set the limits from the extents.
        pad = 0.05 * max(hi - lo) if max(hi - lo) > 0 else 1.0
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
    else:
        ax.text(0.5, 0.5, "no grains or broken bonds to draw", transform=ax.transAxes,
                ha="center", va="center", color="0.4")
    ax.set_aspect("equal")
    ax.set_xlabel(f"{direction_name(h)} (mm)")
    ax.set_ylabel(f"loading axis {direction_name(v)} (mm)")
    ax.set_title(f"fracture ({len(fpos)} broken bonds)", fontsize=10)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", help="the point-load test's run directory")
    parser.add_argument("--out", help="the PNG to write (default: RUN_DIR/point_load.png)")
    args = parser.parse_args()
    if not os.path.isdir(args.run_dir):
        sys.exit(f"plot_point_load: no run directory {args.run_dir}")
    curve_path = os.path.join(args.run_dir, "load_displacement.csv")
    curve = read_table(curve_path)
    if curve is None:
        sys.exit(f"plot_point_load: no {curve_path}")
    for col in ("displacement", "load"):
        if col not in curve:
            sys.exit(f"plot_point_load: {curve_path} has no column '{col}'")
    summary = read_summary(args.run_dir)
    fracture = read_table(os.path.join(args.run_dir, "fracture.csv"))
    grains = read_table(os.path.join(args.run_dir, "grains_final.csv"))

    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5))
    plot_load(left, curve, summary)
    plot_side(right, grains, fracture, summary)
    fig.tight_layout()
    out = args.out or os.path.join(args.run_dir, "point_load.png")
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(out)


if __name__ == "__main__":
    main()
