#!/usr/bin/python3
"""MPI scaling of the CPU solver: 1 vs 2 ranks, strong and weak, with LAMMPS as the peer.

The case is bench/dense_bed.py's dense settling bed (linear spring-dashpot + Coulomb slider,
periodic in x and y, floor plane). Strong scaling: the same N on 1 and 2 ranks. Weak
scaling: N on 1 rank against 2N (a box twice the area) on 2 ranks. pstac reports, per run,
its communication time (the slowest rank's seconds in ghost updates and collective checks)
and the ghost volume; LAMMPS (Debian package, MPI build) runs the same beds for a peer
efficiency measured in the same session.

  bench/mpi_scaling.py [--n 20000] [--steps 2000] [--pstac build/pstac] [--no-lammps]

Writes bench/results/mpi-scaling-<date>.md and prints the table. Run it on an otherwise idle
machine: on 2 cores, 2 ranks leave nothing for anything else.
"""

import argparse
import datetime as dt
import json
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dense_bed as db  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ENV = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1",
           OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def cpu_description():
    cpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
    model = next((l.split(":", 1)[1].strip() for l in cpu.splitlines()
                  if l.startswith("Model name")), "unknown CPU")
    return f"{model}, {os.cpu_count()} cores"


def mpirun(n):
    return ["mpirun", "--oversubscribe", "--bind-to", "core", "-n", str(n)] if n > 1 else []


def pstac_once(exe, d, n_particles, ranks, steps, tag, extra=()):
    with open(os.path.join(d, f"{tag}.ini"), "w") as f:
        f.write(db.pstac_config(n_particles, "slider", steps, out_dir=f"out_{tag}"))
    with open(os.path.join(d, f"{tag}.log"), "w") as log:
        subprocess.run(mpirun(ranks) + [exe, f"{tag}.ini", "-q", *extra], cwd=d, env=ENV,
                       check=True, stdout=log, stderr=subprocess.STDOUT)
    return json.load(open(os.path.join(d, f"out_{tag}", "summary.json")))


def run_pstac(exe, work, n_particles, ranks, steps, extra=(), label="pstac"):
    """Two runs, 1 and steps + 1 steps: the difference times the stepping alone (insertion,
    the first build and output excluded), as LAMMPS' "Loop time" does. `extra`: more
    command-line arguments (e.g. --set simulation.backend=cuda)."""
    d = os.path.join(work, f"{label}_N{n_particles}_np{ranks}")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    one = pstac_once(exe, d, n_particles, ranks, 1, "one", extra)
    s = pstac_once(exe, d, n_particles, ranks, steps + 1, "full", extra)
    dec, dec1 = s["decomposition"], one["decomposition"]
    wall = s["wall_time_s"] - one["wall_time_s"]
    return {
        "wall_s": wall,
        "steps": steps,
        "particles": s["particles"],
        "psps": s["particles"] * steps / wall,
        "comm_ms_per_step": 1e3 * (dec["comm_seconds_max_rank"] - dec1["comm_seconds_max_rank"])
        / steps,
        "halo_kib_per_step": dec["halo_doubles_per_step"] * 8 / 1024,
        "ghosts": dec["ghosts"],
        "imbalance": dec["imbalance"],
        "blocks": dec["blocks"],
        "summary": s,
    }


def run_lammps(exe, work, n_particles, ranks, steps):
    d = os.path.join(work, f"lammps_N{n_particles}_np{ranks}")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    db.write_lammps_data(os.path.join(d, "data.bed"), n_particles,
                         db.rsa_positions(n_particles, db.Params.seed))
    with open(os.path.join(d, "in.lammps"), "w") as f:
        f.write(db.lammps_input("slider", steps))
    subprocess.run(mpirun(ranks) + [exe, "-in", "in.lammps", "-log", "log.lammps", "-screen",
                                    "none"], cwd=d, env=ENV, check=True,
                   stdout=subprocess.DEVNULL)
    r = db.parse_peer_log(os.path.join(d, "log.lammps"))
    return {"wall_s": r["loop_s"], "psps": r["atoms"] * r["steps"] / r["loop_s"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=20000, help="particles per rank (default 20000)")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--pstac", default=os.path.join(ROOT, "build", "pstac"))
    ap.add_argument("--lammps", default=shutil.which("lmp") or "")
    ap.add_argument("--no-lammps", action="store_true")
    ap.add_argument("--workdir", default=os.path.join(ROOT, "build", "bench-mpi"))
    ap.add_argument("--no-results", action="store_true")
    a = ap.parse_args()
    use_lammps = bool(a.lammps) and not a.no_lammps
    n = a.n
    runs = [("strong", n, 1), ("strong", n, 2), ("weak", 2 * n, 2)]
    rows = []
    for kind, np_, ranks in runs:
        print(f"bench-mpi: pstac N={np_} on {ranks} rank(s) ...", flush=True)
        p = run_pstac(a.pstac, a.workdir, np_, ranks, a.steps)
        l = None
        if use_lammps:
            print(f"bench-mpi: lammps N={np_} on {ranks} rank(s) ...", flush=True)
            l = run_lammps(a.lammps, a.workdir, np_, ranks, a.steps)
        rows.append((kind, np_, ranks, p, l))
    base_p = rows[0][3]["psps"]
    base_l = rows[0][4]["psps"] if use_lammps else None
    head = ("| scaling | N | ranks | pstac particle-steps/s | pstac efficiency | comm ms/step "
            "(slowest rank) | halo KiB/step sent | ghosts | imbalance | LAMMPS particle-steps/s "
            "| LAMMPS efficiency | pstac / LAMMPS |")
    lines = [head, "|" + "---|" * 12]
    for kind, np_, ranks, p, l in rows:
        eff = p["psps"] / (ranks * base_p)
        leff = l["psps"] / (ranks * base_l) if l else None
        lines.append(
            f"| {kind if ranks > 1 else 'reference'} | {np_} | {ranks} | {p['psps']:.3g} | "
            f"{100 * eff:.0f} % | {p['comm_ms_per_step']:.3f} | {p['halo_kib_per_step']:.1f} | "
            f"{p['ghosts']} | {p['imbalance']:.3f} | "
            + (f"{l['psps']:.3g} | {100 * leff:.0f} % | {p['psps'] / l['psps']:.2f} |" if l
               else "- | - | - |"))
    table = "\n".join(lines)
    print(table)
    if a.no_results:
        return
    date = dt.date.today().isoformat()
    out = os.path.join(ROOT, "bench", "results", f"mpi-scaling-{date}.md")
    with open(out, "w") as f:
        f.write(f"# MPI scaling, 1 vs 2 ranks ({date})\n\n")
        f.write(f"Machine: {cpu_description()}. Command: `bench/mpi_scaling.py "
                f"--n {n} --steps {a.steps}`. Dense settling bed of bench/dense_bed.py "
                f"(slider model), {a.steps} steps; weak scaling doubles N and the box area. "
                "Efficiency = particle-steps/s / (ranks x the 1-rank figure). comm = the "
                "slowest rank's time in ghost updates and collective checks (it includes "
                "waiting for the other rank, i.e. load imbalance). LAMMPS: Debian package, "
                "`mpirun -n 2 lmp`, same beds and step count.\n\n")
        f.write(table + "\n")
    print(f"bench-mpi: wrote {out}")


if __name__ == "__main__":
    main()
