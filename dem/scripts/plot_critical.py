#!/usr/bin/env python3
"""Plot an alpha_c scan (dem-layer critical CSV): fraction of static layers vs alpha.

usage: plot_critical.py OUT.png SCAN.csv

The PNG is written to a temporary and renamed, never left partial.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "fem", "io", "scripts"))
from granular_tables import plt, read_table, save  # noqa: E402


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 and argv[1] in ("-h", "--help") else 2
    out, path = argv[1], argv[2]
    header, rows = read_table(path)
    alpha = [float(r["alpha_deg"]) for r in rows]
    n = [int(r["realizations"]) for r in rows]
    frac = [float(r["fraction_static"]) for r in rows]
    err = [(f * (1 - f) / max(k, 1)) ** 0.5 for f, k in zip(frac, n)]
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.errorbar(alpha, frac, yerr=err, marker="o", capsize=3)
    ac = header.get("alpha_c_deg", "nan")
    if ac != "nan":
        ax.axvline(float(ac), color="grey", ls="--", label="alpha_c = %.2f deg" % float(ac))
        ax.legend()
    ax.set_xlabel("alpha (deg)")
    ax.set_ylabel("fraction of static layers")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title("%s, %s grains" % (header.get("preparation", "?"), header.get("grains", "?")))
    fig.tight_layout()
    save(fig, out, dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
