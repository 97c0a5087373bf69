#!/usr/bin/env python3
"""fit/study/scripts/jackknife_fits.py on a tiny fit stage (one 3-packing
linear ensemble, spectral fit): one row per ensemble with the stage's value
and stated error, a jackknife error that is sqrt((n-1)/n sum (f_k - mean)^2)
of the three fits of its sets (recomputed here), their ratio, a header with
command, version and seed; an ensemble of one static packing left out; a
rerun fits nothing again; a folder that is not a fit stage is refused in one
line; the sets are fitted with the fit's own options less its inputs and
outputs; --groups 2 gives two sets and the error over them; --alpha keeps
only the ensembles of those angles; a graded scan's grading parameters are
the columns with an _err beyond the four moduli.
usage: test_jackknife_fits.py SCRIPT DEM_LAYER ORTHOFIT"""
import importlib.util
import math
import os
import subprocess
import sys
import tempfile


def check(condition, what):
    if not condition:
        sys.exit("FAILED: " + what)


def main():
    script, dem_layer, orthofit = sys.argv[1:4]
    spec = importlib.util.spec_from_file_location("jackknife_fits", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    table = module.read_table  # the '# key: value' CSV reader of the script itself
    with tempfile.TemporaryDirectory() as d:
        tools = os.path.join(d, "bin")
        os.mkdir(tools)
        os.symlink(dem_layer, os.path.join(tools, "dem-layer"))
        os.symlink(orthofit, os.path.join(tools, "orthofit"))
        ensemble = os.path.join(d, "ensembles", "RL_alpha5")
        subprocess.run([dem_layer, "ensemble", "--protocol", "RL", "--grains", "60", "--alpha", "5", "--theta",
                        "0,30", "--positions", "2", "--realizations", "3", "--seed", "7", "--method", "linear",
                        "--quiet", "--out", ensemble], check=True, stdout=subprocess.DEVNULL)
        single = os.path.join(d, "ensembles", "RL_alpha0")
        subprocess.run([dem_layer, "ensemble", "--protocol", "RL", "--grains", "60", "--alpha", "0", "--theta",
                        "0,30", "--positions", "2", "--realizations", "1", "--seed", "7", "--method", "linear",
                        "--quiet", "--out", single], check=True, stdout=subprocess.DEVNULL)
        stage = os.path.join(d, "fits", "RL_spectral")
        os.makedirs(os.path.join(stage, "input"))
        os.symlink(ensemble, os.path.join(stage, "input", "RL_alpha5"))
        os.symlink(single, os.path.join(stage, "input", "RL_alpha0"))
        subprocess.run([orthofit, "--scan", os.path.join(stage, "input"), "--model", "spectral", "--seed", "1",
                        "--table", os.path.join(stage, "scan.csv"), "--quiet"], check=True, stdout=subprocess.DEVNULL)
        out = os.path.join(d, "jackknife")
        run = [sys.executable, script, stage, "--out", out, "--bin-dir", tools]
        first = subprocess.run(run, check=True, capture_output=True, text=True)
        check("RL_alpha0: fewer than two static packings, no jackknife" in first.stdout,
              "the one-packing ensemble named as left out: " + first.stdout)
        check(not os.path.exists(os.path.join(out, "RL_alpha0")), "nothing written for it")

        header, rows = table(os.path.join(out, "jackknife.csv"))
        _, full = table(os.path.join(stage, "scan.csv"))
        full = [r for r in full if float(r["alpha_deg"]) == 5]
        _, sets = table(os.path.join(out, "RL_alpha5", "fits.csv"))
        check(len(rows) == 1 and rows[0]["preparation"] == "RL" and float(rows[0]["alpha_deg"]) == 5, "one row, RL 5")
        check(rows[0]["sets"] == "3" and len(sets) == 3, "three sets of two packings")
        check(rows[0]["model"] == "spectral", "the stage's model")
        check(header.get("seed") == "1" and header.get("version") and header.get("command", "").startswith(
            "jackknife_fits.py"), "command, version and seed in the header")
        for key in ("G_over_E1", "E2_over_E1", "nu21", "tau_deg"):
            values = [float(s[key]) for s in sets]
            mean = sum(values) / 3
            jack = math.sqrt(2 / 3 * sum((v - mean) ** 2 for v in values))
            got = float(rows[0][key + "_jackknife_err"])
            check(abs(got - jack) <= 1e-5 * jack, f"{key}: jackknife error {got} against {jack}")
            check(rows[0][key] == full[0][key], f"{key}: the stage's value")
            ratio = jack / float(full[0][key + "_err"])
            check(abs(float(rows[0][key + "_ratio"]) - ratio) <= 1e-5 * ratio, f"{key}: ratio")
        check(not os.path.exists(os.path.join(out, "RL_alpha5", "sets")), "the sets removed once fitted")

        fits = os.path.join(out, "RL_alpha5", "fits.csv")
        before = os.stat(fits).st_mtime_ns
        again = subprocess.run(run, check=True, capture_output=True, text=True)
        check(os.stat(fits).st_mtime_ns == before and "$ " not in again.stdout, "a rerun fits nothing again")

        bad = subprocess.run([sys.executable, script, ensemble, "--out", out, "--bin-dir", tools],
                             capture_output=True, text=True)
        check(bad.returncode != 0 and len(bad.stderr.strip().splitlines()) == 1 and "scan.csv" in bad.stderr,
              "a folder that is not a fit stage: one line naming scan.csv, got " + repr(bad.stderr))
        grouped(script, tools, stage, d, table)
        picked = subprocess.run(run + ["--alpha", "5"], check=True, capture_output=True, text=True)
        _, kept = table(os.path.join(out, "jackknife.csv"))
        check(len(kept) == 1 and "RL_alpha0" not in picked.stdout and "$ " not in picked.stdout,
              "--alpha 5: the alpha-0 ensemble not even looked at, got " + picked.stdout)
        bad = subprocess.run(run + ["--alpha", "five"], capture_output=True, text=True)
        check(bad.returncode != 0 and "--alpha" in bad.stderr, "a malformed --alpha refused")
    options_check(module)
    graded_check(module)
    print("ok")


def grouped(script, tools, stage, d, table):
    """--groups 2 on the 3 packings: 2 sets ({0, 1} left out, {2} left out), the error over 2 sets."""
    out = os.path.join(d, "jackknife_groups")
    subprocess.run([sys.executable, script, stage, "--out", out, "--groups", "2", "--bin-dir", tools], check=True,
                   stdout=subprocess.DEVNULL)
    _, rows = table(os.path.join(out, "jackknife.csv"))
    _, sets = table(os.path.join(out, "RL_alpha5", "fits.csv"))
    check(rows[0]["sets"] == "2" and len(sets) == 2, "two sets of groups")
    values = [float(s["G_over_E1"]) for s in sets]
    jack = math.sqrt(1 / 2 * sum((v - sum(values) / 2) ** 2 for v in values))
    check(abs(float(rows[0]["G_over_E1_jackknife_err"]) - jack) <= 1e-5 * jack, "the error over the two groups")
    bad = subprocess.run([sys.executable, script, stage, "--out", out, "--groups", "-1"], capture_output=True, text=True)
    check(bad.returncode != 0 and "--groups" in bad.stderr, "a negative group count refused")


def graded_check(module):
    row = {"alpha_deg": "0", "G_over_E1": "0.3", "G_over_E1_err": "0.01", "tau_deg": "20", "tau_deg_err": "1",
           "surface_ratio": "0.5", "surface_ratio_err": "0.1", "corr_surface_ratio_tau_deg": "0.9",
           "surface_ratio_profile_low": "0.45", "homogeneous_chi2_per_dof": "3"}
    check(module.grading_parameters({"grading": "linear"}, [row]) == [("surface_ratio", "surface_ratio")],
          "the graded scan's grading parameter")
    check(module.grading_parameters({}, [row]) == [], "no grading header, no grading parameter")


def options_check(module):
    check(module.fit_options("orthofit --scan in --model fem --table=t.csv --seed 3 --quiet --starts 2 --plot p.png")
          == ["--model", "fem", "--seed", "3", "--starts", "2"], "the fit's options, less input and outputs")


if __name__ == "__main__":
    main()
