#!/usr/bin/env python3
"""The DEM layer against the fitted continuum (written by `crosscheck`): the
coarse-grained stress change along depth cuts, DEM (dots) and FE (lines), one
row per cut and one column per component, for one theta; with modes, the
DEM / FE frequency ratios and the shape overlaps.

usage: plot_crosscheck.py OUT.png CROSSCHECK_DIR [THETA]

THETA defaults to the first theta of cuts.csv.  The PNG is written to a
temporary and renamed, never left partial.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "fem", "io", "scripts"))
from granular_tables import plt, read_table, save  # noqa: E402

COMPONENTS = (("sigma_tt", r"$\Delta\sigma_{tt}\,h/F_0$"), ("sigma_nn", r"$\Delta\sigma_{nn}\,h/F_0$"),
              ("sigma_tn", r"$\Delta\sigma_{tn}\,h/F_0$"))


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 else 2
    out, folder = argv[1], argv[2]
    header, rows = read_table(os.path.join(folder, "cuts.csv"))
    theta = argv[3] if len(argv) > 3 else rows[0]["theta_deg"]
    rows = [r for r in rows if float(r["theta_deg"]) == float(theta)]
    cuts = sorted({float(r["cut_n_over_h"]) for r in rows})
    modes_path = os.path.join(folder, "modes_compare.csv")
    modes = read_table(modes_path)[1] if os.path.exists(modes_path) else []
    n_rows = len(cuts) + (1 if modes else 0)
    fig, axes = plt.subplots(n_rows, 3, figsize=(12, 2.6 * n_rows), squeeze=False)
    for i, cut in enumerate(cuts):
        cut_rows = [r for r in rows if float(r["cut_n_over_h"]) == cut]
        t = [float(r["t_over_h"]) for r in cut_rows]
        for j, (key, label) in enumerate(COMPONENTS):
            ax = axes[i][j]
            ax.plot(t, [float(r["dem_" + key]) for r in cut_rows], ".", ms=3, label="DEM")
            ax.plot(t, [float(r["fe_" + key]) for r in cut_rows], "-", lw=1.2, label="FE (fit)")
            ax.set_title(f"n/h = {cut:g}", fontsize=9)
            ax.set_ylabel(label)
            if i == len(cuts) - 1 and not modes:
                ax.set_xlabel("t/h")
            if i == 0 and j == 0:
                ax.legend(fontsize=8)
    if modes:
        k = [int(r["mode"]) for r in modes]
        axes[-1][0].plot(k, [float(r["ratio"]) for r in modes], "o")
        axes[-1][0].axhline(1.0, color="gray", lw=0.8)
        axes[-1][0].set_xlabel("mode")
        axes[-1][0].set_ylabel(r"$\omega_{DEM}/\omega_{FE}$")
        axes[-1][1].plot(k, [float(r["dem_omega"]) for r in modes], "o", label="DEM")
        axes[-1][1].plot(k, [float(r["fe_omega"]) for r in modes], "x", label="FE")
        axes[-1][1].set_xlabel("mode")
        axes[-1][1].set_ylabel(r"$\omega/\omega_0$")
        axes[-1][1].legend(fontsize=8)
        axes[-1][2].plot(k, [float(r["best_overlap"]) for r in modes], "o", label="best single FE mode")
        axes[-1][2].plot(k, [float(r["captured_by_near_fe_modes"]) for r in modes], "x",
                        label="span of the FE modes near its frequency")
        axes[-1][2].set_ylim(0, 1.05)
        axes[-1][2].set_xlabel("mode")
        axes[-1][2].set_ylabel("shape overlap")
        axes[-1][2].legend(fontsize=8)
    fig.suptitle(f"alpha = {header.get('alpha_deg', '?')} deg, theta = {theta} deg, "
                 f"E1/kn = {float(header.get('E1_over_kn', 'nan')):.3f}", fontsize=10)
    fig.tight_layout()
    save(fig, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
