#!/usr/bin/env python3
"""Jackknife errors of the fitted moduli of a study, beside the errors the fit states.

For every ensemble a fit stage of granular-study fitted, `dem-layer jackknife`
writes the ensemble's profiles without each static packing in turn, and
`orthofit --scan` fits every set with the options of the stage's own command
(model, seed and any other, less its inputs and outputs).  The
jackknife error of a fitted number f over the n sets is
sqrt((n - 1) / n * sum_k (f_k - mean f)^2): the spread of the moduli over
packings, with whatever the fit's own covariance leaves out (the five theta
profiles of a study come from the same packings and positions, so their
errors are correlated with each other; the fit treats them as independent).

    jackknife_fits.py FIT_STAGE [FIT_STAGE ...] --out DIR [--groups G] [--bin-dir DIR]
                      [--dem-layer PATH] [--orthofit PATH]

FIT_STAGE: a granular-study fit folder (scan.csv and input/ with the
ensembles).  Writes DIR/<ensemble>/fits.csv (the fits of its sets; a rerun
skips the ensembles that have one), DIR/jackknife.csv (per preparation and
alpha: each parameter, its stated error, its jackknife error and their
ratio) and DIR/jackknife.png.  --groups G leaves out G groups of packings in
turn instead of each packing (`dem-layer jackknife --groups`: G fits per
ensemble, not n; the same as delete-one when G >= n).  --alpha A,B,...
jackknifes only the ensembles of those angles.  A graded fit stage (scan.csv
with a `grading` header) also gets the jackknife of each grading parameter
and, where the scan has its profile interval (orthofit --profile), the ratio
of the jackknife error to the interval's half width (`_profile_ratio`).  An ensemble with fewer than two static
packings has no jackknife and is left out, with a line saying so.  The sets
themselves are removed once fitted (`dem-layer jackknife` writes them again
from the records).  granular-study runs it as the stage 'jackknife' of each
fit (fits/jackknife = true).
"""
import argparse
import csv
import math
import os
import shlex
import shutil
import subprocess
import sys

PARAMETERS = [("G_over_E1", "G/E1"), ("E2_over_E1", "E2/E1"), ("nu21", "nu21"), ("tau_deg", "tau (deg)")]


def read_table(path):
    """(header dict, rows as dicts) of a CSV with '# key: value' lines."""
    header, lines = {}, []
    try:
        with open(path) as f:
            for line in f:
                if line.startswith("# "):
                    key, _, value = line[2:].rstrip("\n").partition(": ")
                    header[key] = value
                elif line.strip():
                    lines.append(line)
    except OSError as e:
        sys.exit(f"jackknife_fits.py: cannot read '{path}': {e.strerror}")
    return header, list(csv.DictReader(lines))


# orthofit's options that name its input and outputs, with a value or without.
IO_OPTIONS = {"--scan": 1, "--table": 1, "--json": 1, "--plot": 1, "--profiles-out": 1, "--quiet": 0}


def fit_options(command):
    """The result-changing options of an orthofit command: all but its program, input and outputs."""
    words, options, i = shlex.split(command)[1:], [], 0
    while i < len(words):
        name = words[i].split("=", 1)[0]
        if name in IO_OPTIONS:
            i += 1 + (IO_OPTIONS[name] if "=" not in words[i] else 0)
            continue
        options.append(words[i])
        i += 1
    return options


def option_of(options, name, default):
    return options[options.index(name) + 1] if name in options[:-1] else default


def static_packings(ensemble):
    """How many of the ensemble's realization records came to rest."""
    folder, n = os.path.join(ensemble, "realizations"), 0
    for name in os.listdir(folder) if os.path.isdir(folder) else []:
        if name.startswith("r") and name.endswith(".txt") and ".tmp" not in name:
            with open(os.path.join(folder, name)) as f:
                n += any(line.strip() == "# status: static" for line in f)
    return n


def grading_parameters(header, rows):
    """(column, label) of a graded scan's grading parameters: its columns with an _err beyond the four moduli."""
    if "grading" not in header or not rows:
        return []
    bulk = {key for key, _ in PARAMETERS}
    return [(c[:-4], c[:-4]) for c in rows[0] if c.endswith("_err") and c[:-4] not in bulk and c[:-4] in rows[0]]


def ensemble_alpha(ensemble):
    """The alpha_deg of an ensemble folder's profiles (nan when it has none)."""
    for name in sorted(os.listdir(ensemble)):
        if name.startswith("profile_theta") and name.endswith(".csv"):
            header, _ = read_table(os.path.join(ensemble, name))
            try:
                return float(header.get("alpha_deg", "nan"))
            except ValueError:
                return float("nan")
    return float("nan")


def jackknife_error(values):
    n = len(values)
    mean = sum(values) / n
    return math.sqrt((n - 1) / n * sum((v - mean) ** 2 for v in values))


def run(args):
    """Runs a tool; its output is shown only when it fails (orthofit warns, as it should, that the sets share
    one alpha)."""
    print("$ " + " ".join(shlex.quote(a) for a in args), flush=True)
    done = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.stderr.write(done.stderr)
        sys.exit(f"jackknife_fits.py: '{args[0]}' failed (exit {done.returncode})")


def fit_sets(ensemble, options, groups, out, tools):
    """DIR/<ensemble>/fits.csv, made unless there already."""
    name = os.path.basename(os.path.normpath(ensemble))
    folder = os.path.join(out, name)
    table = os.path.join(folder, "fits.csv")
    if os.path.exists(table):
        return table
    sets = os.path.join(folder, "sets")
    shutil.rmtree(sets, ignore_errors=True)
    run([tools["dem-layer"], "jackknife", ensemble, "--out", sets] + (["--groups", str(groups)] if groups else []))
    run([tools["orthofit"], "--scan", sets] + options + ["--table", table + ".tmp", "--quiet"])
    os.replace(table + ".tmp", table)
    shutil.rmtree(sets)
    return table


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("stages", nargs="+", metavar="FIT_STAGE")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--groups", type=int, default=0, help="groups of packings left out in turn (default 0: each packing)")
    ap.add_argument("--alpha", default="", help="comma-separated angles to jackknife (default: every ensemble)")
    ap.add_argument("--bin-dir", default="", help="folder of dem-layer and orthofit (default: the PATH)")
    ap.add_argument("--dem-layer", default="", help="the dem-layer executable (default: in --bin-dir)")
    ap.add_argument("--orthofit", default="", help="the orthofit executable (default: in --bin-dir)")
    a = ap.parse_args()
    if a.groups < 0:
        sys.exit(f"jackknife_fits.py: --groups must be >= 0, not {a.groups}")
    try:
        only_alpha = {float(x) for x in a.alpha.split(",")} if a.alpha else None
    except ValueError:
        sys.exit(f"jackknife_fits.py: --alpha must be comma-separated angles, not '{a.alpha}'")
    tools = {t: os.path.join(a.bin_dir, t) if a.bin_dir else shutil.which(t) or t for t in ("dem-layer", "orthofit")}
    tools["dem-layer"] = a.dem_layer or tools["dem-layer"]
    tools["orthofit"] = a.orthofit or tools["orthofit"]
    os.makedirs(a.out, exist_ok=True)
    rows, versions, seeds, parameters = [], set(), set(), list(PARAMETERS)
    for stage in a.stages:
        header, full = read_table(os.path.join(stage, "scan.csv"))
        for extra in grading_parameters(header, full):
            if extra not in parameters:
                parameters.append(extra)
        if "command" not in header:
            sys.exit(f"jackknife_fits.py: {stage}/scan.csv names no command to fit the sets with")
        options = fit_options(header["command"])
        model = option_of(options, "--model", "spectral+fem")
        seed = option_of(options, "--seed", header.get("seed", "1"))
        inputs = os.path.join(stage, "input")
        if not os.path.isdir(inputs):
            sys.exit(f"jackknife_fits.py: '{stage}' has no input/ folder of ensembles")
        for entry in sorted(os.listdir(inputs)):
            ensemble = os.path.join(inputs, entry)
            if only_alpha is not None and ensemble_alpha(ensemble) not in only_alpha:
                continue
            if static_packings(ensemble) < 2:
                print(f"{entry}: fewer than two static packings, no jackknife", flush=True)
                continue
            set_header, sets = read_table(fit_sets(ensemble, options, a.groups, a.out, tools))
            versions.add(set_header.get("version", "unknown"))
            seeds.add(seed)
            alpha, prep = sets[0]["alpha_deg"], sets[0]["preparation"]
            match = [r for r in full if r["preparation"] == prep and float(r["alpha_deg"]) == float(alpha)]
            if not match:
                sys.exit(f"jackknife_fits.py: {stage}/scan.csv has no fit of {prep} at alpha {alpha}")
            row = {"preparation": prep, "alpha_deg": alpha, "sets": len(sets), "model": model}
            for key, _ in parameters:
                if key not in match[0]:
                    continue
                stated = float(match[0][key + "_err"])
                jack = jackknife_error([float(s[key]) for s in sets])
                row.update({key: match[0][key], key + "_err": stated, key + "_jackknife_err": jack,
                            key + "_ratio": jack / stated})
                if key + "_profile_low" in match[0]:
                    half = (float(match[0][key + "_profile_high"]) - float(match[0][key + "_profile_low"])) / 2
                    row[key + "_profile_ratio"] = jack / half if half > 0 else float("nan")
            rows.append(row)
    rows.sort(key=lambda r: (r["preparation"], float(r["alpha_deg"])))
    columns = ["preparation", "alpha_deg", "sets", "model"]
    for key, _ in parameters:
        columns += [key, key + "_err", key + "_jackknife_err", key + "_ratio"]
        if any(key + "_profile_ratio" in r for r in rows):
            columns.append(key + "_profile_ratio")
    table = os.path.join(a.out, "jackknife.csv")
    with open(table + ".tmp", "w") as f:
        f.write("# kind: jackknife-fit-errors\n")
        f.write("# command: " + " ".join(shlex.quote(x) for x in ["jackknife_fits.py"] + sys.argv[1:]) + "\n")
        f.write("# version: " + ", ".join(sorted(versions)) + "\n")
        f.write("# seed: " + ", ".join(sorted(seeds)) + "\n")
        f.write(f"# groups: {a.groups}" + (" (each packing left out in turn)" if a.groups == 0 else "") + "\n")
        f.write("# note: *_err is the error the fit states, *_jackknife_err the jackknife over packings (one "
                "left out at a time, or one group of them when there are more packings than groups)\n")
        w = csv.DictWriter(f, columns, restval="nan", lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    os.replace(table + ".tmp", table)
    print(f"{'prep':4} {'alpha':>5} " + " ".join(f"{label:>16}" for _, label in parameters) + "   (jackknife / stated)")
    for r in rows:
        print(f"{r['preparation']:4} {r['alpha_deg']:>5} " +
              " ".join(f"{r[k + '_jackknife_err']:9.4g} ({r[k + '_ratio']:4.1f})" if k in r else f"{'n/a':>16}"
                       for k, _ in parameters))
    plot(rows, parameters, os.path.join(a.out, "jackknife.png"))
    print(f"wrote {table}")


def plot(rows, parameters, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("jackknife_fits.py: no matplotlib, no figure", file=sys.stderr)
        return
    fig, axes = plt.subplots(1, len(parameters), figsize=(3.25 * len(parameters), 3.4), sharey=True)
    for ax, (key, label) in zip(axes, parameters):
        for prep, marker in (("GG", "o"), ("RL", "s")):
            mine = [r for r in rows if r["preparation"] == prep and key in r]
            if mine:
                ax.plot([float(r["alpha_deg"]) for r in mine], [r[key + "_ratio"] for r in mine], marker=marker,
                        label=prep)
        ax.axhline(1, color="grey", lw=0.8)
        ax.set_title(label)
        ax.set_xlabel(r"$\alpha$ (deg)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("jackknife error / stated error")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=110)
    os.replace(path + ".tmp.png", path)


if __name__ == "__main__":
    main()
