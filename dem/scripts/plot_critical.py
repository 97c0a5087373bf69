#!/usr/bin/env python3
"""Plot an alpha_c scan (dem-layer critical CSV): fraction of static layers vs alpha.

usage: plot_critical.py OUT.png SCAN.csv

The PNG is written to a temporary and renamed, never left partial.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 and argv[1] in ("-h", "--help") else 2
    out, path = argv[1], argv[2]
    header, alpha, frac, n = {}, [], [], []
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if line.startswith("#"):
                if ":" in line:
                    k, v = line[1:].split(":", 1)
                    header[k.strip()] = v.strip()
                continue
            if not line or line.startswith("alpha_deg"):
                continue
            a, r, s, fr = line.split(",")
            alpha.append(float(a))
            n.append(int(r))
            frac.append(float(fr))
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
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
