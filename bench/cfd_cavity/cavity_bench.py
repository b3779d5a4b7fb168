#!/usr/bin/env python3
"""Helper of scripts/bench-cfd (run it with /usr/bin/python3): centre lines of an icoFoam case,
errors against Ghia, Ghia & Shin (1982) at Re 100, and the Markdown table.

  cavity_bench.py foam-lines CASE_DIR OUT_DIR
      Reads the cell centres (C, from `postProcess -func writeCellCentres`) and U of the latest
      time directory of CASE_DIR (ASCII, reconstructed), puts the cells on their N x N grid by
      their centres and writes OUT_DIR/line_vertical.csv (u along x = 0.5) and
      OUT_DIR/line_horizontal.csv (v along y = 0.5) with pstac's probe-line header. On a line
      between two cell columns (N even) the value is the mean of the two (linear interpolation
      to the line); the wall values (no slip, the lid at u = 1) close both ends. Prints the
      latest time.
  cavity_bench.py errors GHIA_CSV RUN_DIR
      Max |code - Ghia| over Ghia's Re 100 points for u on x = 0.5 and v on y = 0.5, the code's
      line interpolated linearly to Ghia's coordinates; prints JSON {"u_err": .., "v_err": ..}.
  cavity_bench.py timed DIR LOG OUT_JSON CMD...
      Runs CMD in DIR, its output to LOG, and writes OUT_JSON: wall_s (wall-clock seconds),
      cpu_s (user + system CPU of CMD and its descendants) and other_cores (CPU that the rest of
      the machine used meanwhile, from /proc/stat, in cores: a busy machine shows here). Exits
      with CMD's status.
  cavity_bench.py wait-quiet MAX_S CORES
      Waits until the machine's other processes use less than CORES cores (sampled over 2 s),
      at most MAX_S seconds; prints the load it last saw.
  cavity_bench.py busy ROW_JSON CORES
      Prints "N.NN cores" when the run of ROW_JSON went well but other processes used CORES or
      more during it (then scripts/bench-cfd repeats it), else nothing.
  cavity_bench.py best ROW_JSON...
      The tries of one run: prints the row of the fastest successful one (else the last), with
      the number of tries.
  cavity_bench.py table ROWS_JSONL HEADER_MD OUT_MD
      Markdown table from the rows (one JSON object a line, written by scripts/bench-cfd),
      HEADER_MD in front; prints it and writes OUT_MD.
"""
import csv
import json
import os
import re
import sys

import numpy as np

HEADER = "s [m],x [m],y [m],z [m],u [m/s],v [m/s],w [m/s],p [Pa]"
LID_SPEED = 1.0


# --- icoFoam -----------------------------------------------------------------------------------
def latest_time_dir(case):
    best, best_t = None, -1.0
    for name in os.listdir(case):
        try:
            t = float(name)
        except ValueError:
            continue
        if t > best_t and os.path.isfile(os.path.join(case, name, "U")):
            best, best_t = name, t
    if best is None or best_t <= 0.0:
        raise SystemExit("cavity_bench: no time directory with U after t = 0 in " + case)
    return best


def internal_vectors(path):
    """The internalField of an ASCII volVectorField file as an (n, 3) array."""
    with open(path) as f:
        text = f.read()
    m = re.search(r"internalField\s+nonuniform\s+List<vector>\s*(\d+)\s*\(", text)
    if not m:
        raise SystemExit("cavity_bench: %s has no ASCII nonuniform internalField" % path)
    n = int(m.group(1))
    body = text[m.end():]
    nums = re.findall(r"\(\s*([-+0-9.eE]+)\s+([-+0-9.eE]+)\s+([-+0-9.eE]+)\s*\)", body[: 200 * n + 100])
    if len(nums) < n:
        raise SystemExit("cavity_bench: %s: %d vectors read, %d expected" % (path, len(nums), n))
    return np.array(nums[:n], dtype=float)


def foam_lines(case, out):
    tdir = latest_time_dir(case)
    U = internal_vectors(os.path.join(case, tdir, "U"))
    cpath = os.path.join(case, tdir, "C")
    if not os.path.isfile(cpath):
        raise SystemExit("cavity_bench: no %s (run postProcess -func writeCellCentres)" % cpath)
    C = internal_vectors(cpath)
    n = int(round(np.sqrt(len(U))))
    if n * n != len(U) or len(C) != len(U):
        raise SystemExit("cavity_bench: %d cells is not an N x N grid" % len(U))
    h = 1.0 / n
    i = np.rint(C[:, 0] / h - 0.5).astype(int)
    j = np.rint(C[:, 1] / h - 0.5).astype(int)
    if (i.min() < 0 or j.min() < 0 or i.max() >= n or j.max() >= n
            or np.abs(C[:, 0] - (i + 0.5) * h).max() > 1e-6 * h
            or np.abs(C[:, 1] - (j + 0.5) * h).max() > 1e-6 * h):
        raise SystemExit("cavity_bench: the cell centres are not a uniform %d x %d grid" % (n, n))
    u = np.full((n, n), np.nan)
    v = np.full((n, n), np.nan)
    u[i, j] = U[:, 0]
    v[i, j] = U[:, 1]
    if np.isnan(u).any():
        raise SystemExit("cavity_bench: some cells of the %d x %d grid are missing" % (n, n))
    centres = (np.arange(n) + 0.5) * h
    mid = n // 2
    cols = [mid - 1, mid] if n % 2 == 0 else [mid]
    # u on x = 0.5 against y; v on y = 0.5 against x; the walls close the ends
    s = np.concatenate([[0.0], centres, [1.0]])
    u_line = np.concatenate([[0.0], u[cols, :].mean(axis=0), [LID_SPEED]])
    v_line = np.concatenate([[0.0], v[:, cols].mean(axis=1), [0.0]])
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "line_vertical.csv"), "w") as f:
        f.write(HEADER + "\n")
        for sk, uk in zip(s, u_line):
            f.write("%.9g,0.5,%.9g,0.05,%.9g,nan,0,nan\n" % (sk, sk, uk))
    with open(os.path.join(out, "line_horizontal.csv"), "w") as f:
        f.write(HEADER + "\n")
        for sk, vk in zip(s, v_line):
            f.write("%.9g,%.9g,0.5,0.05,nan,%.9g,0,nan\n" % (sk, sk, vk))
    print(tdir)


# --- errors against Ghia -------------------------------------------------------------------------
def ghia_re100(path):
    rows = {"u": [], "v": []}
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    for r in csv.DictReader(lines):
        rows[r["section"]].append((float(r["coord"]), float(r["Re100"])))
    return {k: np.array(sorted(v)) for k, v in rows.items()}


def read_line(run, name, along, comp):
    with open(os.path.join(run, "line_%s.csv" % name)) as f:
        rdr = csv.reader(f)
        head = [h.strip() for h in next(rdr)]
        ia, ic = head.index(along), head.index(comp)
        data = np.array([(float(r[ia]), float(r[ic])) for r in rdr if r])
    order = np.argsort(data[:, 0])
    return data[order, 0], data[order, 1]


def errors(ghia_csv, run):
    ref = ghia_re100(ghia_csv)
    y, u = read_line(run, "vertical", "y [m]", "u [m/s]")
    x, v = read_line(run, "horizontal", "x [m]", "v [m/s]")
    eu = max(abs(np.interp(c, y, u) - g) for c, g in ref["u"]) / LID_SPEED
    ev = max(abs(np.interp(c, x, v) - g) for c, g in ref["v"]) / LID_SPEED
    print(json.dumps({"u_err": float(eu), "v_err": float(ev)}))


# --- timing -----------------------------------------------------------------------------------
def machine_busy_s():
    """CPU seconds spent by all cores so far, idle and iowait excluded."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    busy = sum(v[:8]) - v[3] - v[4]  # user nice system idle iowait irq softirq steal
    return busy / os.sysconf("SC_CLK_TCK")


def timed(workdir, log, out_json, cmd):
    import resource
    import subprocess
    import time
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    b0, t0 = machine_busy_s(), time.monotonic()
    with open(log, "w") as f:
        rc = subprocess.call(cmd, cwd=workdir, stdout=f, stderr=subprocess.STDOUT)
    t1, b1 = time.monotonic(), machine_busy_s()
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    wall = t1 - t0
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    other = max(0.0, (b1 - b0) - cpu) / wall if wall > 0 else 0.0
    with open(out_json, "w") as f:
        json.dump({"wall_s": wall, "cpu_s": cpu, "other_cores": other}, f)
    sys.exit(rc)


def wait_quiet(max_s, cores):
    import time
    t_end = time.monotonic() + float(max_s)
    while True:
        b0, t0 = machine_busy_s(), time.monotonic()
        time.sleep(2.0)
        load = (machine_busy_s() - b0) / (time.monotonic() - t0)
        if load < float(cores) or time.monotonic() >= t_end:
            print("%.2f" % load)
            return
        time.sleep(3.0)


def read_row(path):
    with open(path) as f:
        lines = [l for l in f if l.strip()]
    if not lines:
        return {"ok": False, "note": "no result (%s)" % path}
    return json.loads(lines[-1])


def busy(path, cores):
    r = read_row(path)
    if r.get("ok") and r.get("other_cores", 0.0) >= float(cores):
        print("%.2f cores" % r["other_cores"])


def best(paths):
    rows = [read_row(p) for p in paths]
    good = [r for r in rows if r.get("ok")]
    pick = min(good, key=lambda r: r["wall_s"]) if good else rows[-1]
    pick["tries"] = len(rows)
    if good and len(rows) > 1:
        pick["detail"] = pick.get("detail", "") + "; fastest of %d tries (walls %s s: the " \
            "machine was busy)" % (len(rows), ", ".join("%.1f" % r["wall_s"] for r in good))
    print(json.dumps(pick))


# --- table ---------------------------------------------------------------------------------------
def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def table(rows_path, header_path, out_path):
    rows = [json.loads(l) for l in open(rows_path) if l.strip()]
    foam = {(r["ranks"], r["N"]): r for r in rows if r["code"] == "icoFoam" and r.get("ok")}
    lines = [
        "| code | ranks | N | steps | dt [s] | t at stop [s] | stopped by | wall [s] | "
        "s per cell-step | per cell-step / icoFoam | wall / icoFoam | max abs u err | "
        "max abs v err | other load [cores] |",
        "|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in sorted(rows, key=lambda r: (r["N"], r["ranks"], r["code"] != "pstac")):
        if not r.get("ok"):
            lines.append("| %s | %d | %d | %s |" % (r["code"], r["ranks"], r["N"],
                                                  " | ".join(["-"] * 3 + [r.get("note", "failed")]
                                                             + ["-"] * 7)))
            continue
        ref = foam.get((r["ranks"], r["N"]))
        ratio_cs = ratio_w = None
        if ref is not None and r["code"] != "icoFoam":
            ratio_cs = r["s_per_cell_step"] / ref["s_per_cell_step"]
            ratio_w = r["wall_s"] / ref["wall_s"]
        elif ref is not None:
            ratio_cs = ratio_w = 1.0
        ratio_note = "n/a (no icoFoam)" if ref is None else None
        lines.append("| %s | %d | %d | %d | %.4g | %.3f | %s | %.2f | %.3e | %s | %s | %.4f | %.4f | %s |" % (
            r["code"], r["ranks"], r["N"], r["steps"], r["dt_s"], r["time_s"], r["stopped_by"],
            r["wall_s"], r["s_per_cell_step"],
            ratio_note or fmt(ratio_cs, ".2f"), ratio_note or fmt(ratio_w, ".2f"),
            r["u_err"], r["v_err"], fmt(r.get("other_cores"), ".2f")))
    text = open(header_path).read().rstrip() + "\n\n" + "\n".join(lines) + "\n"
    extra = [r for r in rows if r.get("ok") and r.get("detail")]
    if extra:
        text += "\nPer run, from each code's own output:\n\n"
        for r in sorted(extra, key=lambda r: (r["N"], r["ranks"], r["code"] != "pstac")):
            text += "- %s, %d rank(s), N = %d: %s\n" % (r["code"], r["ranks"], r["N"], r["detail"])
    sys.stdout.write(text)
    with open(out_path, "w") as f:
        f.write(text)


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    cmd, args = sys.argv[1], sys.argv[2:]
    if cmd == "foam-lines" and len(args) == 2:
        foam_lines(*args)
    elif cmd == "errors" and len(args) == 2:
        errors(*args)
    elif cmd == "timed" and len(args) >= 4:
        timed(args[0], args[1], args[2], args[3:])
    elif cmd == "wait-quiet" and len(args) == 2:
        wait_quiet(*args)
    elif cmd == "busy" and len(args) == 2:
        busy(*args)
    elif cmd == "best" and len(args) >= 1:
        best(args)
    elif cmd == "table" and len(args) == 3:
        table(*args)
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main()
