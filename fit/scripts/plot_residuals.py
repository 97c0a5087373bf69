#!/usr/bin/env python3
"""Residuals (model - data) / err of the homogeneous and the graded fits, per
theta, from the table that `orthofit --model graded --residuals` writes.
With the fit's JSON (`--json`) and the layer's micro_profiles.csv
(`dem-layer micro`), a third panel draws the coordination number Z versus the
height n/h beside the fitted modulus E1(n) (units of the base value).

usage: plot_residuals.py OUT.png RESIDUALS.csv [FIT.json MICRO_PROFILES.csv]

The PNG is written to a temporary and renamed, never left partial.
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "fem", "io", "scripts"))
from granular_tables import plt, read_table, save  # noqa: E402


def main(argv):
    if len(argv) in (2,) and argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0
    if len(argv) not in (3, 5):
        print(__doc__)
        return 2
    out, table = argv[1], argv[2]
    header, rows = read_table(table)
    thetas = sorted({float(r["theta_deg"]) for r in rows})
    with_micro = len(argv) == 5
    fig, axes = plt.subplots(1, 3 if with_micro else 2, figsize=(15 if with_micro else 10, 4.5),
                             constrained_layout=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (component, label) in enumerate((("nn", r"$\sigma_{nn}$"), ("tn", r"$\sigma_{tn}$"))):
        ax = axes[k]
        for i, theta in enumerate(thetas):
            sel = [r for r in rows if float(r["theta_deg"]) == theta]
            t = [float(r["t_over_h"]) for r in sel]
            c = colors[i % len(colors)]
            ax.plot(t, [float(r[component + "_homogeneous"]) for r in sel], "--", color=c, lw=0.8)
            ax.plot(t, [float(r[component + "_graded"]) for r in sel], "-", color=c, lw=1.2,
                    label=r"$\theta$ = %g" % theta)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xlabel("t / h")
        ax.set_ylabel("(model - data) / err")
        ax.set_title(label + ": homogeneous (dashed), graded (solid)")
    axes[0].legend(fontsize=8)
    if with_micro:
        with open(argv[3], encoding="utf-8") as f:
            fit = json.load(f)
        h_over_d = float(header["h_over_d"])
        _, micro = read_table(argv[4])
        z = [r for r in micro if r["quantity"] == "Z"]
        n = [0.5 * (float(r["y_lo_over_d"]) + float(r["y_hi_over_d"])) / h_over_d for r in z]
        ax = axes[2]
        ax.errorbar(n, [float(r["mean"]) for r in z], yerr=[float(r["err"]) for r in z], fmt="o", ms=3, color="k",
                    label="Z (micro_profiles.csv)")
        ax.set_xlabel("n / h (0: base, 1: surface)")
        ax.set_ylabel("Z")
        twin = ax.twinx()
        p = fit["moduli_profile"]
        twin.plot(p["n_over_h"], p["E1"], "r-", label="fitted E1(n) / E1(0)")
        twin.set_ylabel("E1(n) / E1(0)", color="r")
        # One legend for both axes: two side by side overlapped.
        handles = ax.get_legend_handles_labels()[0] + twin.get_legend_handles_labels()[0]
        ax.legend(handles, [h.get_label() for h in handles], loc="lower left", fontsize=8)
    fig.suptitle(header.get("grading", ""), fontsize=8)
    save(fig, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
