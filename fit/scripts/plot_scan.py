#!/usr/bin/env python3
"""Orthotropic parameters versus alpha (like Figs. 3 and 4c of Atman et al.),
with one-sigma error bars, from the table that `orthofit --scan` writes.

usage: plot_scan.py OUT.png [--label TEXT] SCAN.csv [[--label TEXT] SCAN2.csv ...]

Each preparation of each table is one series, named after the preparation,
or "TEXT, preparation" when --label TEXT precedes the table (to tell studies
apart).  The PNG is written to a temporary and renamed, never left partial.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "fem", "io", "scripts"))
from granular_tables import plt, read_table as read_rows, save  # noqa: E402

PANELS = (("G_over_E1", r"$G/E_1$"), ("E2_over_E1", r"$E_2/E_1$"), ("nu21", r"$\nu_{21}$"),
          ("tau_deg", r"$\tau$ (deg)"))


def read_table(path):
    return sorted(read_rows(path)[1], key=lambda r: float(r["alpha_deg"]))


def number(text):
    return float(text) if text not in ("", "inf", "nan") else float("nan")


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 else 2
    out = argv[1]
    tables, label = [], ""
    args = iter(argv[2:])
    for a in args:
        if a == "--label":
            label = next(args, "")
        else:
            tables.append((a, label))
            label = ""
    # Labelled studies get a legend row of their own below the panels: long
    # labels inside a panel would hide its points.
    labelled = any(study for _, study in tables)
    fig, grid = plt.subplots(3 if labelled else 2, 2, figsize=(9, 8.2 if labelled else 6.5), constrained_layout=True,
                             sharex=True, gridspec_kw={"height_ratios": [1, 1, 0.3] if labelled else [1, 1]})
    axes = grid[:2]
    if labelled:
        for ax in grid[2]:
            ax.remove()
        for ax in axes[1]:  # sharex had left the tick labels to the removed row
            ax.tick_params(labelbottom=True)
    for path, study in tables:
        rows = read_table(path)
        by_prep = {}
        for r in rows:
            by_prep.setdefault(r.get("preparation", ""), []).append(r)
        for prep, series in by_prep.items():
            alpha = [number(r["alpha_deg"]) for r in series]
            for ax, (key, label) in zip(axes.flat, PANELS):
                ax.errorbar(alpha, [number(r[key]) for r in series], yerr=[number(r[key + "_err"]) for r in series],
                            fmt="o-", ms=4, capsize=2,
                            label=", ".join(x for x in (study, prep) if x) or os.path.basename(path))
                ax.set_ylabel(label)
    for ax in axes[1]:
        ax.set_xlabel(r"$\alpha$ (deg)")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    if labelled:
        fig.legend(*axes[0][0].get_legend_handles_labels(), loc="lower center", fontsize=8)
    else:
        axes[0][0].legend(fontsize=8)
    save(fig, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
