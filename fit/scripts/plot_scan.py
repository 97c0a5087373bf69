#!/usr/bin/env python3
"""Orthotropic parameters versus alpha (like Figs. 3 and 4c of Atman et al.),
with one-sigma error bars, from the table that `orthofit --scan` writes.

usage: plot_scan.py OUT.png [--label TEXT] [--errors JACKKNIFE.csv] SCAN.csv [...]

Each preparation of each table is one series, named after the preparation,
or "TEXT, preparation" when --label TEXT precedes the table (to tell studies
apart).  --errors JACKKNIFE.csv before a table takes its error bars from the
'<parameter>_jackknife_err' columns of that table (jackknife_fits.py), matched
by preparation and alpha: the fit's own stated errors are 2 to 6 times too
small (fit/README).  Points without a jackknife error keep the stated one and
are drawn open.  The PNG is written to a temporary and renamed, never left
partial.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "fem", "io", "scripts"))
from granular_tables import plt, read_table as read_rows, save  # noqa: E402

PANELS = (("G_over_E1", r"$G/E_1$"), ("E2_over_E1", r"$E_2/E_1$"), ("nu21", r"$\nu_{21}$"),
          ("tau_deg", r"$\tau$ (deg)"))


def number(text):
    return float(text) if text not in (None, "", "inf", "nan") else float("nan")


def series(scan_path, errors_path=None):
    """{preparation: {"alpha": [...], key: [...], key + "_err": [...], key + "_jackknife": [bool]}}
    sorted by alpha; the error of a point is its jackknife error when errors_path
    has a finite one at its (preparation, alpha), else the stated one."""
    jackknife = {}
    if errors_path:
        for r in read_rows(errors_path)[1]:
            jackknife[(r.get("preparation", ""), number(r["alpha_deg"]))] = r
    out = {}
    for r in sorted(read_rows(scan_path)[1], key=lambda r: number(r["alpha_deg"])):
        prep, alpha = r.get("preparation", ""), number(r["alpha_deg"])
        s = out.setdefault(prep, {"alpha": []})
        s["alpha"].append(alpha)
        j = jackknife.get((prep, alpha), {})
        for key, _ in PANELS:
            je = number(j.get(key + "_jackknife_err"))
            s.setdefault(key, []).append(number(r[key]))
            s.setdefault(key + "_err", []).append(je if math.isfinite(je) else number(r[key + "_err"]))
            s.setdefault(key + "_jackknife", []).append(math.isfinite(je))
    return out


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 else 2
    out = argv[1]
    tables, label, errors = [], "", None
    args = iter(argv[2:])
    for a in args:
        if a == "--label":
            label = next(args, "")
        elif a == "--errors":
            errors = next(args, None)
        else:
            tables.append((a, label, errors))
            label, errors = "", None
    # Labelled studies get a legend row of their own below the panels: long
    # labels inside a panel would hide its points.
    labelled = any(study for _, study, _ in tables)
    fig, grid = plt.subplots(3 if labelled else 2, 2, figsize=(9, 8.2 if labelled else 6.5), constrained_layout=True,
                             sharex=True, gridspec_kw={"height_ratios": [1, 1, 0.3] if labelled else [1, 1]})
    axes = grid[:2]
    if labelled:
        for ax in grid[2]:
            ax.remove()
        for ax in axes[1]:  # sharex had left the tick labels to the removed row
            ax.tick_params(labelbottom=True)
    kinds = set()
    for path, study, errors_path in tables:
        for prep, s in series(path, errors_path).items():
            name = ", ".join(x for x in (study, prep) if x) or os.path.basename(path)
            for ax, (key, label) in zip(axes.flat, PANELS):
                line = ax.errorbar(s["alpha"], s[key], yerr=s[key + "_err"], fmt="-", capsize=2, label=name)
                color = line[0].get_color()
                for filled in (True, False):
                    pts = [(a, v) for a, v, j in zip(s["alpha"], s[key], s[key + "_jackknife"]) if j == filled]
                    if pts:
                        kinds.add(filled)
                        ax.plot(*zip(*pts), "o", ms=4, color=color, mfc=color if filled else "white")
                ax.set_ylabel(label)
    for ax in axes[1]:
        ax.set_xlabel(r"$\alpha$ (deg)")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    if True in kinds:
        fig.suptitle("error bars: jackknife over packings" + (" (filled), stated by the fit (open)" if False in kinds
                                                              else ""), fontsize=9)
    if labelled:
        fig.legend(*axes[0][0].get_legend_handles_labels(), loc="lower center", fontsize=8)
    else:
        axes[0][0].legend(fontsize=8)
    save(fig, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
