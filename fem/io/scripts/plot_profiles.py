#!/usr/bin/env python3
"""Plot stress-response profiles (FORMATS.md CSV): sigma_nn and sigma_tn panels.

usage: plot_profiles.py OUT.png DATA.csv... [--model MODEL.csv...] [--title TEXT]

DATA files are drawn as points (with error bars when they have *_err columns),
MODEL files as lines; each theta gets its own colour, matched by theta_deg.
The PNG is written to a temporary and renamed, never left partial.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_profile(path):
    header, rows, columns = {}, [], None
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                if ":" in line:
                    k, v = line[1:].split(":", 1)
                    header[k.strip()] = v.strip()
                continue
            if columns is None:
                columns = [c.strip() for c in line.split(",")]
                continue
            rows.append([float(x) for x in line.split(",")])
    cols = {name: [r[i] for r in rows] for i, name in enumerate(columns or [])}
    return header, cols


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 else 2
    out = argv[1]
    data, model, title, target = [], [], None, "data"
    i = 2
    while i < len(argv):
        a = argv[i]
        if a == "--model":
            target = "model"
        elif a == "--title":
            title = argv[i + 1]
            i += 1
        else:
            (data if target == "data" else model).append(a)
        i += 1

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    colours = {}
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]

    def colour(theta):
        if theta not in colours:
            colours[theta] = cycle[len(colours) % len(cycle)]
        return colours[theta]

    for path in data:
        h, c = read_profile(path)
        theta = h.get("theta_deg", "?")
        label = f"{h.get('source', 'data')} theta={theta}"
        for ax, key in zip(axes, ("sigma_nn", "sigma_tn")):
            err = c.get(key + "_err")
            if err is not None and any(e > 0 for e in err):
                ax.errorbar(c["t_over_h"], c[key], yerr=err, fmt="o", ms=2.5, lw=0.6,
                            color=colour(theta), label=label)
            else:
                ax.plot(c["t_over_h"], c[key], "o", ms=2.5, color=colour(theta), label=label)
    for path in model:
        h, c = read_profile(path)
        theta = h.get("theta_deg", "?")
        label = f"{h.get('source', 'model')} theta={theta}"
        for ax, key in zip(axes, ("sigma_nn", "sigma_tn")):
            ax.plot(c["t_over_h"], c[key], "-", lw=1.4, color=colour(theta), label=label)

    for ax, name in zip(axes, (r"$\sigma_{nn} h / F_0$", r"$\sigma_{tn} h / F_0$")):
        ax.set_xlabel(r"$t / h$")
        ax.set_ylabel(name)
        ax.axhline(0, color="0.6", lw=0.5)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    if title:
        fig.suptitle(title, fontsize=9)
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=130)
    os.replace(tmp, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
