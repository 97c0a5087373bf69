#!/usr/bin/env python3
"""The static fraction of an alpha_c scan under the creep verdict, from its status files.

usage: critical_by_creep.py SCAN.csv.work [--creep-distance 1] [--out TABLE.csv] [--plot FIG.png]

dem-layer critical --flow-rule free-dynamics calls a layer flowing when it has
not come to rest by itself within --free-time.  A layer that has not, but has
moved less than D <d> along t (status-file key free_displacement), did not
flow: only its vibrations outlasted the free time.  `--free-creep-distance D`
makes that verdict in the preparation itself (and then polishes such a layer
with FIRE, which may still find it flowing if the polish moves it by more than
--flow-distance); this script applies it to the layers of a finished scan, so
both verdicts are compared on the same layers.  A scan run with
--free-creep-distance D' gives both as well: its status files name the
verdict (free_verdict rest, still, flowing; in files written before that key
the still ones are the static layers that ran the whole free time, which
also counts a layer that came to rest in the last window).  Give D = D'.  Per angle: layers at rest by
themselves, still ones (not at rest, moved less than D), flowing ones, and
alpha_c of both verdicts where the static fraction first falls to 1/2 or below
(linear interpolation, as dem-layer critical).  Status files written before
free_displacement was recorded cannot be judged: the script says so and stops.
The table and the figure (both static fractions versus alpha, with binomial
error bars) are written to temporaries and renamed.
"""
import argparse
import glob
import math
import os
import re
import sys


def read_status(path):
    header = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("# ") and ": " in line:
                key, _, value = line[2:].rstrip("\n").partition(": ")
                header[key] = value
    return header


def critical_angle(alphas, fractions):
    """Where the static fraction first falls to 1/2 or below (dem-layer critical's rule)."""
    for k, f in enumerate(fractions):
        if f <= 0.5:
            if k == 0:
                return alphas[0]
            f0 = fractions[k - 1]
            return alphas[k - 1] + (f0 - 0.5) / (f0 - f) * (alphas[k] - alphas[k - 1])
    return math.nan


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("work", help="the scan's work folder (SCAN.csv.work, one status file per preparation)")
    ap.add_argument("--creep-distance", type=float, default=1.0, help="D, <d> (default 1)")
    ap.add_argument("--out", help="write the table here (CSV with a # header)")
    ap.add_argument("--plot", help="draw both static fractions versus alpha here (PNG)")
    a = ap.parse_args()
    if not a.creep_distance > 0:
        sys.exit("critical_by_creep.py: --creep-distance must be > 0")
    files = sorted(glob.glob(os.path.join(a.work, "alpha*_r*.txt")))
    if not files:
        sys.exit(f"critical_by_creep.py: '{a.work}' holds no status file of a scan (alpha*_r*.txt)")
    per_angle = {}
    for path in files:
        m = re.match(r"alpha([+-][0-9.]+)_r\d+\.txt$", os.path.basename(path))
        if not m:
            continue
        h = read_status(path)
        if "status" not in h:
            sys.exit(f"critical_by_creep.py: {path}: no status")
        if h.get("flow_rule") != "free-dynamics":
            sys.exit(f"critical_by_creep.py: {path}: flow rule '{h.get('flow_rule')}', not free-dynamics")
        # A scan run with --free-creep-distance: its static layers that did not come to rest
        # (free_verdict still; before that key, those that ran the whole free time).
        if "free_verdict" in h:
            still_static = h["free_verdict"] == "still"
        else:
            still_static = float(h.get("free_creep_distance", "0")) > 0 and float(h.get("free_time_run", "0")) >= float(
                h["free_time"]
            )
        if h["status"] == "static":
            kind = "still" if still_static else "rest"
        elif "free_displacement" not in h:
            sys.exit(f"critical_by_creep.py: {path}: written before free_displacement was recorded")
        else:
            kind = "still" if abs(float(h["free_displacement"])) < a.creep_distance else "flowing"
        counts = per_angle.setdefault(float(m.group(1)), {"rest": 0, "still": 0, "flowing": 0})
        counts[kind] += 1
    alphas = sorted(per_angle)
    rows = []
    for alpha in alphas:
        c = per_angle[alpha]
        n = c["rest"] + c["still"] + c["flowing"]
        rows.append((alpha, n, c["rest"], c["still"], c["flowing"], c["rest"] / n, (c["rest"] + c["still"]) / n))
    ac_rest = critical_angle(alphas, [r[5] for r in rows])
    ac_creep = critical_angle(alphas, [r[6] for r in rows])
    lines = [
        "# kind: dem-critical-creep-verdict",
        "# source: " + os.path.normpath(a.work),
        "# creep_distance: %g" % a.creep_distance,
        "# alpha_c_rest_deg: %.10g" % ac_rest,
        "# alpha_c_creep_deg: %.10g" % ac_creep,
        "# command: " + " ".join(["critical_by_creep.py"] + sys.argv[1:]),
        "alpha_deg,realizations,at_rest,still,flowing,fraction_static_rest,fraction_static_creep",
    ]
    lines += ["%g,%d,%d,%d,%d,%.10g,%.10g" % r for r in rows]
    text = "\n".join(lines) + "\n"
    if a.out:
        tmp = a.out + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, a.out)
    if a.plot:
        plot(a.plot, rows, ac_rest, ac_creep, a.creep_distance, os.path.basename(os.path.normpath(a.work)))
    sys.stdout.write(text)


def plot(path, rows, ac_rest, ac_creep, distance, title):
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "fem", "io", "scripts"))
    from granular_tables import plt, save

    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    alpha = [r[0] for r in rows]
    for col, label, ac, marker in ((5, "came to rest within T", ac_rest, "o"),
                                   (6, "or moved < %g <d> (creep verdict)" % distance, ac_creep, "s")):
        f = [r[col] for r in rows]
        err = [(x * (1 - x) / r[1]) ** 0.5 for x, r in zip(f, rows)]
        if ac != ac:
            text = "alpha_c above the range"
        elif f[0] <= 0.5:
            text = "alpha_c at or below %g deg" % alpha[0]
        else:
            text = "alpha_c %.2f deg" % ac
        ax.errorbar(alpha, f, yerr=err, marker=marker, capsize=3, label="%s (%s)" % (label, text))
    ax.set_xlabel("alpha (deg)")
    ax.set_ylabel("fraction of static layers")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title(title.replace(".csv.work", ""))
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    save(fig, path)


if __name__ == "__main__":
    main()
