#!/usr/bin/python3
"""Multi-GPU (and multi-rank CPU) scaling: weak and strong, one GPU per rank.

Weak scaling: --per-rank particles on each of --ranks ranks (the box grows with N). Strong
scaling: --strong particles in all, on each rank count. The case is bench/dense_bed.py's
dense settling bed (linear spring-dashpot + Coulomb slider). Each run is timed by the
difference of a 1-step and a (steps + 1)-step run, so set-up is excluded. The table says
which backend each run actually used (provenance.json), the particle-steps/s in all and per
rank, the parallel efficiency against the 1-rank run, and the slowest rank's communication
time per step.

  bench/gpu_scaling.py --backend cuda --ranks 1 2 4 8 --per-rank 2000000 --strong 8000000
  bench/gpu_scaling.py --backend cpu --ranks 1 2 --per-rank 20000 --strong 40000

On a machine with fewer GPUs than ranks the ranks share the GPUs (local rank modulo the
visible devices). Writes bench/results/scaling-<label>-<date>.md (--label, default from the
backend and the card or CPU).
"""

import argparse
import datetime as dt
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mpi_scaling as ms  # noqa: E402

ROOT = ms.ROOT


def device_name(backend):
    if backend == "cuda":
        try:
            out = subprocess.run(["nvidia-smi", "--query-gpu=name", "--format=csv,noheader"],
                                 capture_output=True, text=True, timeout=20).stdout.strip()
            names = out.splitlines()
            return f"{len(names)} x {names[0]}" if names else "no GPU"
        except (OSError, subprocess.TimeoutExpired):
            return "no GPU"
    return ms.cpu_description()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--backend", choices=["cpu", "cuda", "auto"], default="cuda")
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--per-rank", type=int, default=2000000)
    ap.add_argument("--strong", type=int, default=8000000)
    ap.add_argument("--steps", type=int, default=500)
    ap.add_argument("--pstac", default=os.path.join(ROOT, "build", "pstac"))
    ap.add_argument("--workdir", default=os.path.join(ROOT, "build", "bench-scaling"))
    ap.add_argument("--label", default="")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results"))
    a = ap.parse_args()
    extra = ["--set", f"simulation.backend={a.backend}"]
    rows = []
    for kind, n_of in (("weak", lambda r: a.per_rank * r), ("strong", lambda r: a.strong)):
        base = None
        for r in a.ranks:
            n = n_of(r)
            print(f"scaling: {kind}, {n} particles on {r} rank(s), backend {a.backend} ...",
                  flush=True)
            res = ms.run_pstac(a.pstac, a.workdir, n, r, a.steps, extra,
                               label=f"{kind}_{a.backend}")
            used = res["summary"].get("backend", "cpu")
            base = base or (res["psps"], r)
            eff = (res["psps"] / base[0]) / (r / base[1]) if kind == "strong" else \
                (res["psps"] / r) / (base[0] / base[1])
            rows.append((kind, n, r, used, res, eff))
    dev = device_name(a.backend)
    head = ("| scaling | N | ranks | backend used | particle-steps/s | per rank | efficiency | "
            "comm ms/step (slowest rank) | halo KiB/step | imbalance |")
    lines = [head, "|" + "---|" * 10]
    for kind, n, r, used, res, eff in rows:
        lines.append(f"| {kind} | {n} | {r} | {used} | {res['psps']:.3g} | "
                     f"{res['psps'] / r:.3g} | {100 * eff:.0f} % | {res['comm_ms_per_step']:.3f} | "
                     f"{res['halo_kib_per_step']:.1f} | {res['imbalance']:.3f} |")
    table = "\n".join(lines)
    print(table)
    date = dt.date.today().isoformat()
    label = a.label or f"{a.backend}-" + "".join(c if c.isalnum() else "-" for c in dev)[:40]
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, f"scaling-{label}-{date}.md")
    with open(path, "w") as f:
        f.write(f"# Scaling, backend {a.backend}, on {dev} ({date})\n\n")
        f.write(f"Command: `bench/gpu_scaling.py --backend {a.backend} --ranks "
                f"{' '.join(map(str, a.ranks))} --per-rank {a.per_rank} --strong {a.strong} "
                f"--steps {a.steps}`. Dense settling bed (bench/dense_bed.py, slider), "
                f"{a.steps} timed steps. Efficiency: weak = rate per rank over the 1-rank "
                "rate; strong = speed-up over the rank-count ratio. 'backend used' is what "
                "the run reported: a run asked for cuda that fell back to the CPU says so.\n\n")
        f.write(table + "\n")
    print(f"scaling: wrote {path}")


if __name__ == "__main__":
    main()
