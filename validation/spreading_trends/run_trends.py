#!/usr/bin/python3
"""Spreading trends of the thesis (ch. 7 and 8) checked against pstac's own scatter.

Each check runs a small full-factorial farm (`pstac` scenario farm, one run per rank at a time)
of the strip in config/farm/spreading-strip.ini (-psd.ini) with replicate seeds (the heap's random
packing), and compares replicate means: a trend "A < B" AGREES when mean(B) - mean(A) exceeds
twice its standard error (the replicates' scatter), DISAGREES when it is below minus twice
that, and is UNRESOLVED in between. A check prints PASS only when pstac agrees with the
thesis; a disagreement is reported with the numbers, not tuned away.

  heap       (ch. 7, fig. 7.9 discussion) the clockwise roller (omega < 0, thesis sign) leaves
             the smallest heap in front of it: heap(-20 rad/s) < heap(0) and < heap(+20)
             (table 7.3's extremes; at -20 rad/s the 10 mm roller rolls on the layer).
  roughness  (ch. 7) rougher substrates take up more powder: less heap is left after a pass
             over Sq = 99 um than over a flat substrate (omega = 0).
  psd        (ch. 8, figs. 8.12, 8.13; Sq = 79 um, U = 100 mm/s) with the size distribution Ms
             falls as omega rises (0 -> 20 rad/s); with monodisperse powder it hardly changes
             (its change lies within twice its standard error, or is smaller than the PSD's);
             and the monodisperse powder's Rq is larger than the PSD's.

The psd check is costly on a CPU (the PSD's time step is 10 times shorter and it has 2.6 times
as many particles: about 50 min per run on one core); run it with --backend cuda on a GPU.

Usage: run_trends.py PSTAC SOURCE_DIR WORK_DIR [--checks heap,roughness,psd] [--seeds N]
                     [--backend cpu|cuda] [--ranks N] [--mono-backend cpu --mono-ranks N]
                     [MPIEXEC...]
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys

def base_config(src, name, work, backend, as_name=None):
    """config/farm/NAME with its include made absolute and the backend set, in WORK (as
    AS_NAME if given)."""
    where = os.path.join(src, "config", "farm")
    text = open(os.path.join(where, name)).read()
    text = re.sub(r"^include = (.*)$",
                  lambda m: "include = " + os.path.normpath(os.path.join(where, m.group(1))),
                  text, flags=re.M)
    text = text.replace("[simulation]\n", f"[simulation]\nbackend = {backend}\n", 1)
    path = os.path.join(work, as_name or name)
    open(path, "w").write(text)
    return path


def farm(args, name, base, factors, ranks=None):
    """Runs one farm; returns its ok rows as dicts of floats keyed by bare column names."""
    return farm_rows(name, start_farm(args, name, base, factors, ranks))


def start_farm(args, name, base, factors, ranks=None):
    """Starts one farm (RANKS runs at a time, args.ranks unless given); see farm_rows."""
    d = os.path.join(args.work, name)
    ini = os.path.join(args.work, name + ".ini")
    lines = ["[run]", "scenario = farm", "", "[farm]", f"base = {base}", "ranks_per_run = 1", "",
             "[design]", "type = full_factorial", ""]
    for fname, (key, levels) in factors.items():
        lines += [f"[factor.{fname}]", f"key = {key}", "levels = " + ", ".join(levels), ""]
    lines += ["[output]", f"dir = {d}", ""]
    open(ini, "w").write("\n".join(lines))
    cmd = args.mpiexec + ["-n", str(ranks or args.ranks), args.pstac, ini]
    print("run:", " ".join(cmd), flush=True)
    log = open(os.path.join(args.work, name + ".log"), "w")
    return d, subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, text=True), log


def farm_rows(name, started):
    """Waits for a farm from start_farm; returns its ok rows (see farm)."""
    d, proc, log = started
    proc.wait()
    log.close()
    print(f"{name}: " + "\n".join(open(log.name).read().splitlines()[-3:]), flush=True)
    rows = []
    with open(os.path.join(d, "results.csv")) as f:
        for row in csv.DictReader(f):
            if row["status"] != "ok":
                print(f"FAIL  {name}: point {row['point']} is {row['status']}")
                continue
            clean = {}
            for k, v in row.items():
                try:
                    clean[k.split(" [")[0]] = float(v)
                except (TypeError, ValueError):
                    clean[k.split(" [")[0]] = v
            rows.append(clean)
    return rows


def stats(rows, output, **where):
    vals = [r[output] for r in rows if all(abs(r[k] - v) < 1e-12 * max(1.0, abs(v))
                                           for k, v in where.items())]
    n = len(vals)
    mean = sum(vals) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in vals) / (n - 1)) if n > 1 else float("nan")
    return mean, sd, n


def less(a, b):
    """Verdict on mean(a) < mean(b): (word, difference, 2 standard errors)."""
    diff = b[0] - a[0]
    se2 = 2 * math.sqrt(a[1] ** 2 / a[2] + b[1] ** 2 / b[2])
    word = "AGREES" if diff > se2 else ("DISAGREES" if diff < -se2 else "UNRESOLVED")
    return word, diff, se2


def fmt(s, scale, unit):
    return f"{s[0] * scale:.4g} ± {s[1] * scale:.2g} {unit} (n = {s[2]})"


def report(results, check, claim, verdicts, detail):
    ok = all(v[0] == "AGREES" for v in verdicts)
    print(f"{'PASS' if ok else 'FAIL'}  {check}: {claim}: " +
          "; ".join(f"{v[0].lower()} (difference {v[1]:.3g}, 2 SE {v[2]:.3g})" for v in verdicts))
    for line in detail:
        print("      " + line)
    results[check] = {"claim": claim, "pass": ok, "verdicts": [list(v) for v in verdicts],
                      "detail": detail}
    return ok


def main():
    p = argparse.ArgumentParser()
    p.add_argument("pstac")
    p.add_argument("src")
    p.add_argument("work")
    p.add_argument("--checks", default="heap,roughness")
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--backend", default="cpu")
    p.add_argument("--ranks", type=int, default=2)
    p.add_argument("--mono-backend", default="",
                   help="psd check: run the monodisperse farm on this backend, beside the PSD's")
    p.add_argument("--mono-ranks", type=int, default=0,
                   help="runs at a time of that monodisperse farm (default --ranks)")
    p.add_argument("mpiexec", nargs="*", default=[])
    # The MPI launcher's own options (--oversubscribe) are not this script's: keep them.
    args, extra = p.parse_known_args()
    args.mpiexec = list(args.mpiexec) + extra
    if not args.mpiexec:
        args.mpiexec = ["mpirun", "--oversubscribe"]
    os.makedirs(args.work, exist_ok=True)
    seeds = [str(s) for s in range(1, args.seeds + 1)]
    mono = base_config(args.src, "spreading-strip.ini", args.work, args.backend)
    results, ok = {}, True
    mg = 1e6  # kg -> mg
    checks = args.checks.split(",")
    if "heap" in checks:
        rows = farm(args, "heap", mono, {"omega": ("spreading.omega", ["-20", "0", "20"]),
                                         "seed": ("simulation.seed", seeds)})
        h = {w: stats(rows, "heap_mass", omega=w) for w in (-20.0, 0.0, 20.0)}
        ok &= report(results, "heap", "the clockwise roller leaves the smallest heap",
                     [less(h[-20.0], h[0.0]), less(h[-20.0], h[20.0])],
                     [f"heap left at omega {w:+.0f} rad/s: {fmt(h[w], mg, 'mg')}" for w in h] +
                     [f"layer mass Ms at omega {w:+.0f} rad/s: "
                      f"{fmt(stats(rows, 'layer_mass', omega=w), mg, 'mg')}" for w in h])
    if "roughness" in checks:
        rows = farm(args, "roughness", mono, {"sq": ("spreading.sq", ["0", "99um"]),
                                              "seed": ("simulation.seed", seeds)})
        h = {s: stats(rows, "heap_mass", sq=s) for s in (0.0, 99e-6)}
        m = {s: stats(rows, "layer_mass", sq=s) for s in (0.0, 99e-6)}
        ok &= report(results, "roughness", "a rough substrate (Sq 99 um) takes up more powder "
                     "than a flat one: less heap is left", [less(h[99e-6], h[0.0])],
                     [f"heap left over Sq {s * 1e6:.0f} um: {fmt(h[s], mg, 'mg')}" for s in h] +
                     [f"layer mass Ms over Sq {s * 1e6:.0f} um: {fmt(m[s], mg, 'mg')}" for s in m])
    if "psd" in checks:
        psd = base_config(args.src, "spreading-strip-psd.ini", args.work, args.backend)
        f = {"omega": ("spreading.omega", ["0", "20"]), "seed": ("simulation.seed", seeds),
             "sq": ("spreading.sq", ["79um"])}
        # The monodisperse farm is ten times cheaper: with --mono-backend it runs on that
        # backend (the CPU cores of a GPU machine) beside the PSD farm.
        if args.mono_backend and args.mono_backend != args.backend:
            mono_b = base_config(args.src, "spreading-strip.ini", args.work, args.mono_backend,
                                 "spreading-strip-" + args.mono_backend + ".ini")
            started_m = start_farm(args, "psd-mono", mono_b, f, args.mono_ranks)
            rows_p = farm(args, "psd-psd", psd, f)
            rows_m = farm_rows("psd-mono", started_m)
        else:
            rows_m = farm(args, "psd-mono", mono, f)
            rows_p = farm(args, "psd-psd", psd, f)
        Mm = {w: stats(rows_m, "layer_mass", omega=w) for w in (0.0, 20.0)}
        Mp = {w: stats(rows_p, "layer_mass", omega=w) for w in (0.0, 20.0)}
        Rm = {w: stats(rows_m, "layer_roughness", omega=w) for w in (0.0, 20.0)}
        Rp = {w: stats(rows_p, "layer_roughness", omega=w) for w in (0.0, 20.0)}
        falls = less(Mp[20.0], Mp[0.0])
        mono_change = less(Mm[20.0], Mm[0.0])
        # "Hardly changes": the monodisperse change is within its scatter, or smaller than the
        # PSD's relative fall.
        rel_m = abs(Mm[0.0][0] - Mm[20.0][0]) / Mm[0.0][0]
        rel_p = (Mp[0.0][0] - Mp[20.0][0]) / Mp[0.0][0]
        hardly = ("AGREES" if mono_change[0] == "UNRESOLVED" or rel_m < rel_p else "DISAGREES",
                  rel_p - rel_m, 0.0)
        detail = [f"Ms {kind} at omega {w:.0f} rad/s: {fmt(s[w], mg, 'mg')}"
                  for kind, s in (("PSD", Mp), ("mono", Mm)) for w in s]
        detail.append(f"relative change of Ms from 0 to 20 rad/s: PSD {-rel_p:+.1%}, mono "
                      f"{(Mm[20.0][0] - Mm[0.0][0]) / Mm[0.0][0]:+.1%}")
        ok &= report(results, "psd_mass", "with the PSD Ms falls as omega rises; monodisperse "
                     "Ms hardly changes", [falls, hardly], detail)
        ok &= report(results, "psd_roughness", "monodisperse powder over-predicts Rq against "
                     "the PSD", [less(Rp[w], Rm[w]) for w in (0.0, 20.0)],
                     [f"Rq {kind} at omega {w:.0f} rad/s: {fmt(s[w], 1e6, 'um')}"
                      for kind, s in (("PSD", Rp), ("mono", Rm)) for w in s])
    json.dump(results, open(os.path.join(args.work, "trends.json"), "w"), indent=2)
    print(f"trends: {'all agree with the thesis' if ok else 'see FAIL lines'}; "
          f"{os.path.join(args.work, 'trends.json')}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
