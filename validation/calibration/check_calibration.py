#!/usr/bin/python3
"""Checks a calibration study directory: each stage converged, the replicate mean of the
accepted trial (recomputed from trials.csv, not taken from the study's own summary) lies within
the study's tolerance of its target, and the avatar file holds the calibrated values and loads
as an include. Prints one PASS/FAIL line per quantity.
Usage: check_calibration.py STUDY_DIR PSTAC_EXE"""
import csv
import json
import math
import subprocess
import sys
from pathlib import Path


def main():
    study, pstac = Path(sys.argv[1]), sys.argv[2]
    fails = 0

    def report(ok, what):
        nonlocal fails
        print(("PASS  " if ok else "FAIL  ") + what)
        fails += 0 if ok else 1

    summary = json.loads((study / "calibration.json").read_text())
    rows = list(csv.DictReader(open(study / "trials.csv")))
    for stage, key, col in (("ve1", "mu_pp", "mu_pp"), ("ve2", "mu_pv", "mu_pv")):
        st = summary["stages"][key]
        target, tol = st["target"], st["tolerance"]
        if st["evaluations"] == 0:  # fixed in the study config (a one-stage test)
            print(f"SKIP  {key} = {st['value']:.4f}: fixed in the study config, not calibrated")
            continue
        # The accepted trial: the stage's value, and for VE2 the final mu_pp too (the coupled
        # step runs VE2 at several mu_pp).
        sel = [r for r in rows if r["stage"] == stage and
               math.isclose(float(r[col]), st["value"], rel_tol=1e-5) and
               (stage == "ve1" or math.isclose(float(r["mu_pp"]), summary["mu_pp"],
                                                rel_tol=1e-5))]
        if not sel:
            report(False, f"{key}: no trial at the reported value {st['value']}")
            continue
        angles = [float(r["response"]) for r in sel]
        mean = sum(angles) / len(angles)
        err = mean - target
        report(st["converged"] and abs(err) <= tol,
               f"{key} = {st['value']:.4f}: VE angle {mean:.2f} deg from {len(angles)} "
               f"replicate(s), target {target:.2f} deg, error {err:+.2f} deg, tolerance "
               f"{tol:.2f} deg ({st['evaluations']} trials)")
    avatar = Path(summary["avatar"])
    text = avatar.read_text() if avatar.exists() else ""
    for key, section in (("mu_pp", "contact.glass.glass"), ("mu_pv", "contact.glass.vessel")):
        block = text.split(f"[{section}]")[1].split("[")[0] if f"[{section}]" in text else ""
        vals = [float(l.split("=")[1].split("#")[0]) for l in block.splitlines()
                if l.startswith("friction")]
        report(len(vals) == 1 and math.isclose(vals[0], summary[key], rel_tol=1e-5),
               f"avatar {avatar.name}: [{section}] friction = {vals} (study: {summary[key]:.6g})")
    # The avatar must work as an include of an ordinary config.
    probe = study / "uses_avatar.ini"
    probe.write_text(f"[run]\nscenario = pile\ninclude = {avatar.resolve()}\n[simulation]\n"
                     "duration = 0.1s\n[insert.a]\nmode = lattice\nregion = box\n"
                     "lo = 0, 0, 0\nhi = 10mm, 10mm, 10mm\nmaterial = glass\ndiameter = 2mm\n"
                     "[domain]\nlo = -1, -1, -1\nhi = 1, 1, 1\n")
    r = subprocess.run([pstac, str(probe), "--check"], capture_output=True, text=True)
    report(r.returncode == 0, "avatar loads as an include (pstac --check): " +
           (r.stdout + r.stderr).strip().splitlines()[-1] if (r.stdout + r.stderr).strip()
           else "avatar loads as an include (pstac --check)")
    sys.exit(1 if fails else 0)


if __name__ == "__main__":
    main()
