#!/usr/bin/env python3
"""The graded fit's false grading on homogeneous layers: how often a
one-parameter grading's profile interval leaves out the homogeneous layer,
and how far it puts it, when the truth is homogeneous.

For each seed, `make-synthetic-profiles --model fem` writes the profiles of a
homogeneous orthotropic layer with ensemble noise, and `orthofit --model
graded --grading G --profile` fits them, G `linear` (the homogeneous layer is
r = 1, the range's end), `rotation` (rotation = 0, inside the range) or
`anisotropy` (ratio 1, inside).  If
the profile's threshold (one stated error's rise of chi2) is right, the
homogeneous value lies inside the interval in about 68 % of the seeds, and
the homogeneous layer's distance z = sqrt(chi2 rise / threshold) exceeds 1
and 2 in about 32 % and 4.6 % of them inside the range (chi2 with one degree
of freedom), half that for `linear` (r <= 1 is a boundary: the rise is 0
half the time).  Both count noise only: the synthetic data have no misfit,
unlike the DEM's.

    graded_null_test.py --out DIR [--grading linear|rotation|anisotropy] [--seeds N] [--axis-starts N]
                        [--orthofit PATH] [--synthetic PATH] [--theta LIST] [--realizations N]
                        [--noise X] [...material]

Writes DIR/null_test.csv (one row per seed: the extra parameter, its stated
error, the profile interval and its open sides, the threshold, z, the
chi2/dof of both fits), resumable: a rerun fits only the seeds it lacks.
Prints the fractions above.  Seed k's profiles and fit stay in DIR/seedK/.
"""
import argparse
import csv
import json
import math
import os
import shlex
import shutil
import subprocess
import sys

# Per family: the extra parameter, its homogeneous value, and the expected
# fractions of z > 1 and z > 2 (at the range's end, half the two-sided ones).
FAMILIES = {"linear": ("surface_ratio", 1.0, 16, 2.3), "rotation": ("surface_rotation_deg", 0.0, 32, 4.6),
            "anisotropy": ("surface_anisotropy_ratio", 1.0, 32, 4.6)}


def columns(extra):
    return ["seed", extra, extra + "_err", "profile_low", "profile_high", "low_open", "high_open", "threshold",
            "z_homogeneous", "chi2_per_dof", "homogeneous_chi2_per_dof", "n_points"]


def fit_seed(a, seed):
    folder = os.path.join(a.out, f"seed{seed}")
    profiles = os.path.join(folder, "profiles")
    fit = os.path.join(folder, "fit.json")
    if not os.path.exists(fit):
        shutil.rmtree(profiles, ignore_errors=True)
        subprocess.run([a.synthetic, "--model", "fem", "--out", profiles, "--seed", str(seed), "--theta", a.theta,
                        "--n-realizations", str(a.realizations), "--realization-noise", str(a.noise),
                        "--G-over-E1", str(a.G_over_E1), "--E2-over-E1", str(a.E2_over_E1), "--nu21", str(a.nu21),
                        "--tau", str(a.tau)], check=True, stdout=subprocess.DEVNULL)
        starts = ["--axis-starts", str(a.axis_starts)] if a.axis_starts else []
        subprocess.run([a.orthofit, profiles, "--model", "graded", "--grading", a.grading, "--profile", "--quiet",
                        "--json", fit + ".tmp"] + starts, check=True, stdout=subprocess.DEVNULL)
        os.replace(fit + ".tmp", fit)
    with open(fit) as f:
        j = json.load(f)
    if j["grading_family"] != a.grading:
        sys.exit(f"graded_null_test.py: {fit} is a fit of '{j['grading_family']}', not '{a.grading}': use another --out")
    extra = FAMILIES[a.grading][0]
    p = j["profiles"][0]
    n = j["n_points"]
    rise = j["homogeneous"]["chi2"] - p["chi2_min"]
    version = j.get("version", "unknown")
    return version, {"seed": seed, extra: j[extra], extra + "_err": j[extra + "_err"],
            "profile_low": p["low"], "profile_high": p["high"], "low_open": int(p["low_open"]),
            "high_open": int(p["high_open"]), "threshold": p["threshold"],
            "z_homogeneous": math.sqrt(max(0.0, rise) / p["threshold"]), "chi2_per_dof": j["chi2_per_dof"],
            "homogeneous_chi2_per_dof": j["homogeneous"]["chi2_per_dof"], "n_points": n}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--grading", default="linear", choices=sorted(FAMILIES), help="the family fitted (default linear)")
    ap.add_argument("--seeds", type=int, default=20, help="seeds 1..N (default 20)")
    ap.add_argument("--axis-starts", type=int, default=0, help="orthofit --axis-starts (default: orthofit's)")
    ap.add_argument("--orthofit", default=shutil.which("orthofit") or "orthofit")
    ap.add_argument("--synthetic", default=shutil.which("make-synthetic-profiles") or "make-synthetic-profiles")
    ap.add_argument("--theta", default="-60,-30,0,30,60", help="load angles (default: the study's five)")
    ap.add_argument("--realizations", type=int, default=150)
    ap.add_argument("--noise", type=float, default=0.15, help="noise of one realization, sigma h / F0")
    ap.add_argument("--G-over-E1", type=float, default=0.33)
    ap.add_argument("--E2-over-E1", type=float, default=0.65)
    ap.add_argument("--nu21", type=float, default=0.25)
    ap.add_argument("--tau", type=float, default=-20.0)
    a = ap.parse_args()
    if a.seeds < 1:
        sys.exit(f"graded_null_test.py: --seeds must be >= 1, not {a.seeds}")
    if a.axis_starts < 0:
        sys.exit(f"graded_null_test.py: --axis-starts must be >= 0 (0: orthofit's default), not {a.axis_starts}")
    extra, homogeneous, expected1, expected2 = FAMILIES[a.grading]
    os.makedirs(a.out, exist_ok=True)
    rows, versions = [], set()
    for seed in range(1, a.seeds + 1):
        version, row = fit_seed(a, seed)
        versions.add(version)
        rows.append(row)
        r = rows[-1]
        print(f"seed {seed}: {extra} = {r[extra]:.4f} +- {r[extra + '_err']:.4f}, profile "
              f"[{r['profile_low']:.4f}, {r['profile_high']:.4f}], z = {r['z_homogeneous']:.2f}", flush=True)
    table = os.path.join(a.out, "null_test.csv")
    with open(table + ".tmp", "w") as f:
        f.write("# kind: graded-null-test\n")
        f.write(f"# grading: {a.grading}\n")
        f.write("# command: " + " ".join(shlex.quote(x) for x in ["graded_null_test.py"] + sys.argv[1:]) + "\n")
        f.write("# version: " + ", ".join(sorted(versions)) + "\n")
        f.write(f"# seed: 1 to {a.seeds}\n")
        f.write(f"# truth: homogeneous G/E1 {a.G_over_E1} E2/E1 {a.E2_over_E1} nu21 {a.nu21} tau {a.tau} deg\n")
        w = csv.DictWriter(f, columns(extra), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    os.replace(table + ".tmp", table)
    n = len(rows)
    inside = sum(r["profile_low"] <= homogeneous <= r["profile_high"] for r in rows)
    above1 = sum(r["z_homogeneous"] > 1 for r in rows)
    above2 = sum(r["z_homogeneous"] > 2 for r in rows)
    print(f"{n} homogeneous layers: {extra} = {homogeneous:g} inside the profile interval in {inside} "
          f"({100 * inside / n:.0f} %, expected 68 %); z > 1 in {above1} ({100 * above1 / n:.0f} %, expected "
          f"{expected1} %); z > 2 in {above2} ({100 * above2 / n:.0f} %, expected {expected2} %)")
    print(f"wrote {table}")


if __name__ == "__main__":
    main()
