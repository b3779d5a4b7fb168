#!/usr/bin/env python3
"""Hidden-effect tests of `pstac diagnose` on oblique impacts (validation/diagnosis_hidden).

For every case and seed a generator (`pstac synthesize`) runs the impact avatar of
config/diagnose/impacts with a hidden extension (or none) at a hidden strength, adds Gaussian
noise and writes only the measured file; the truth goes to a separate JSON that only this
judge reads, after the diagnosis has answered. The diagnosis (`mpirun -n 2 pstac diagnose`)
sees the measured file, the avatar and a catalogue. Prints one PASS/FAIL line per judged
quantity, the confusion matrix (true effect against the answer) and the recovered strengths,
writes them to OUT/confusion.md and exits 1 when any check fails.

Usage: run_hidden_effects.py PSTAC SOURCE_DIR OUT_DIR [MPIEXEC...]
"""
import json
import os
import shutil
import subprocess
import sys

PAIR = "contact.alumina.plate"
# name: (hidden overrides, catalogue variant, expected answer, expected cause(s), strength),
# optionally followed by a second acceptable (answer, causes): an honest "confounded" naming
# the truth among others, where the noise can hide the difference.
CASES = {
    # The plain spring and micro-slip predict the held-out points equally well; the training fit
    # tells them apart by BIC (bic_decisive) in most seeds, else the answer is confounded.
    "tangential_compliance": ([f"{PAIR}.tangential=history", f"{PAIR}.kt_ratio=1"],
                              "full", "named", {"tangential_compliance"}, 1.0,
                              ("confounded", {"microslip", "tangential_compliance"})),
    "rolling_resistance": ([f"{PAIR}.rolling=constant", f"{PAIR}.rolling_friction=0.01"],
                           "full", "named", {"rolling_resistance"}, 0.01),
    "cohesion": ([f"{PAIR}.cohesion=pulloff", f"{PAIR}.work_of_adhesion=300"],
                 "full", "named", {"cohesion"}, 300.0),
    "hertz": ([f"{PAIR}.normal=hertz"], "full", "named", {"hertz"}, None),
    "none": ([], "full", "no_extension_justified", set(), None),
    "restitution_moved": ([f"{PAIR}.restitution=0.8", f"{PAIR}.friction=0.13"],
                          "full", "no_extension_justified", set(), None),
    "outside_catalogue": ([f"{PAIR}.cohesion=pulloff", f"{PAIR}.work_of_adhesion=300"],
                          "no_cohesion", "unexplained", set(), None),
    # JKR against DMT: impacts see only the pull-off force c pi W R*, so the coefficient c and
    # the work of adhesion W cannot be told apart from them (a real ambiguity of adhesion data).
    "confusable_adhesion": ([f"{PAIR}.cohesion=pulloff", f"{PAIR}.work_of_adhesion=300"],
                            "jkr_dmt", "confounded", {"cohesion", "cohesion_dmt"}, None),
    "microslip": ([f"{PAIR}.tangential=microslip", f"{PAIR}.kt_ratio=1"],
                  "full", "named", {"microslip"}, 1.0,
                  ("confounded", {"microslip", "tangential_compliance"})),
}
SEEDS = [1, 2, 3, 4, 5]

EXTRA_DMT = f"""
[candidate.cohesion_dmt]
help = constant pull-off force 2 pi W R* (DMT) while in contact
switch = {PAIR}.cohesion=pulloff, {PAIR}.pulloff_coefficient=2
parameter = {PAIR}.work_of_adhesion
range = 0J/m2, 400J/m2
nesting = 0
"""


def catalogue(src, variant):
    text = open(os.path.join(src, "config/diagnose/impacts/catalogue-impact.ini")).read()
    if variant == "no_cohesion":
        head, rest = text.split("[candidate.cohesion]")
        text = head + rest[rest.index("[candidate.hertz]"):]
    if variant == "jkr_dmt":
        text += EXTRA_DMT
    return text


def binomial_quantile(n, p, q):
    """Smallest k with P(X <= k) >= q for X ~ Binomial(n, p)."""
    from math import comb
    total = 0.0
    for k in range(n + 1):
        total += comb(n, k) * p ** k * (1 - p) ** (n - k)
        if total >= q:
            return k
    return n


def run(cmd, log):
    with open(log, "w") as f:
        r = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        print(open(log).read())
        raise SystemExit(f"FAIL command {' '.join(cmd)} exited {r.returncode} (log {log})")


def main():
    pstac, src, out = sys.argv[1], sys.argv[2], sys.argv[3]
    mpi = sys.argv[4:] or ["mpirun", "--oversubscribe"]
    ex = os.path.join(src, "config/diagnose/impacts")
    os.makedirs(out, exist_ok=True)
    failures = 0
    misses = recoveries = 0
    results = []
    # PSTAC_HIDDEN_CASES=a,b runs only those cases (for exploring; ctest runs all).
    only = set(filter(None, os.environ.get("PSTAC_HIDDEN_CASES", "").split(",")))
    for name, (hidden, variant, want, causes, strength, *alternative) in CASES.items():
        if only and name not in only:
            continue
        for seed in SEEDS:
            case = os.path.join(out, f"{name}-s{seed}")
            # A fresh folder: a runs.tsv left by an earlier build must not answer for this one.
            shutil.rmtree(case, ignore_errors=True)
            hidden_dir = os.path.join(case, "truth")  # the diagnosis never reads this folder
            os.makedirs(hidden_dir, exist_ok=True)
            measured = os.path.join(case, "measured.csv")
            truth = os.path.join(hidden_dir, "truth.json")
            run([pstac, os.path.join(ex, "synthesize.ini"), "-q",
                 "--set", "synthesize.hidden=" + ", ".join(hidden),
                 "--set", f"synthesize.seed={1000 + seed}",
                 "--set", f"synthesize.measured={measured}",
                 "--set", f"synthesize.truth={truth}",
                 "--set", f"output.dir={os.path.join(hidden_dir, 'runs')}"],
                os.path.join(hidden_dir, "synthesize.log"))
            cat = os.path.join(case, "catalogue.ini")
            open(cat, "w").write(catalogue(src, variant))
            diag = os.path.join(case, "diagnose.ini")
            body = open(os.path.join(ex, "diagnose.ini")).read()
            body = body.replace("file = measured-impacts.csv", f"file = {measured}")
            body = body.replace("config = avatar-impact.ini", f"config = {os.path.join(ex, 'avatar-impact.ini')}")
            body = body.replace("include = catalogue-impact.ini", f"include = {cat}")
            body = body.replace("seed = 1", f"seed = {seed}")
            body = body.replace("dir = results/diagnose-impacts", f"dir = {os.path.join(case, 'diagnosis')}")
            open(diag, "w").write(body)
            run(mpi + ["-n", "2", pstac, diag, "-q"], os.path.join(case, "diagnose.log"))
            doc = json.load(open(os.path.join(case, "diagnosis", "diagnosis.json")))
            # Only now is the truth read.
            t = json.load(open(truth))
            assert t["hidden"] == hidden, "truth file does not match the case"
            answer = doc["answer"]
            named = set()
            if doc.get("cause"):
                named.add(doc["cause"])
            named.update(doc.get("confounded_with", []))
            ok = (answer == want and named == causes) or any(
                answer == a and named == c for a, c in alternative)
            label = "PASS" if ok else "FAIL"
            failures += not ok
            print(f"{label}  {name}/seed={seed} answer: value={answer}:{','.join(sorted(named)) or '-'} "
                  f"reference={want}:{','.join(sorted(causes)) or '-'}")
            rec = {"case": name, "seed": seed, "answer": answer, "named": sorted(named)}
            if strength is not None and answer == "named" and named == causes:
                fit = next(c["fit"] for c in doc["candidates"] if c["name"] == doc["cause"])
                lo, hi = fit["interval"]
                inside = lo <= strength <= hi
                misses += not inside
                recoveries += 1
                print(f"{'INFO' if inside else 'INFO (outside)'}  {name}/seed={seed} strength: value={fit['strength']:.5g} "
                      f"reference={strength:.5g} interval=[{lo:.5g}, {hi:.5g}]")
                rec.update(strength=fit["strength"], interval=[lo, hi], truth=strength)
            results.append(rec)
    # Coverage of the reported intervals: at confidence c each misses with probability 1 - c,
    # so the count of misses is judged against the binomial's 99th percentile (not 0).
    conf = 0.95
    allowed = binomial_quantile(recoveries, 1 - conf, 0.99)
    ok = misses <= allowed
    failures += not ok
    print(f"{'PASS' if ok else 'FAIL'}  strength_coverage: value={misses} misses of {recoveries} "
          f"reference=at most {allowed} (99th percentile of Binomial({recoveries}, {1 - conf:.2f}))")
    # Confusion matrix: true case against the answer (answer:cause).
    cols = sorted({r["answer"] + (":" + "+".join(r["named"]) if r["named"] else "") for r in results})
    lines = ["| true effect \\ answer | " + " | ".join(cols) + " |",
             "|---|" + "---|" * len(cols)]
    for name in CASES:
        row = [r for r in results if r["case"] == name]
        counts = [sum(1 for r in row if r["answer"] + (":" + "+".join(r["named"]) if r["named"] else "") == c)
                  for c in cols]
        lines.append(f"| {name} | " + " | ".join(str(c) if c else "" for c in counts) + " |")
    strengths = ["| case | seed | truth | recovered | interval |", "|---|---|---|---|---|"]
    for r in results:
        if "strength" in r:
            strengths.append(f"| {r['case']} | {r['seed']} | {r['truth']:.4g} | {r['strength']:.4g} | "
                             f"[{r['interval'][0]:.4g}, {r['interval'][1]:.4g}] |")
    report = ("# Hidden-effect tests of the diagnosis (impacts, 2 ranks)\n\n"
              f"Seeds {SEEDS} for every case (noise seed 1000 + s, held-out split seed s).\n\n"
              "## Confusion matrix\n\n" + "\n".join(lines) +
              "\n\n## Recovered strengths\n\n" + "\n".join(strengths) + "\n")
    open(os.path.join(out, "confusion.md"), "w").write(report)
    print(report)
    print(f"{len(results)} cases, {misses} of {recoveries} strengths outside their interval, "
          f"{failures} failed checks")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
