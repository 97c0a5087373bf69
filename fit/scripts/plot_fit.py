#!/usr/bin/env python3
"""Figure of an orthotropic fit (like Fig. 1 of Atman et al.): data with error
bars and the fitted model, one panel for sigma_nn and one for sigma_tn, every
theta in its own colour.

usage: plot_fit.py OUT.png --data DATA.csv... --fit FIT.csv... [--title TEXT]

Profiles are read with the reader of fem/io/scripts/plot_profiles.py; the PNG
is written to a temporary and renamed, never left partial.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "fem", "io", "scripts"))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_profiles import read_profile  # noqa: E402


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 else 2
    out, lists, title, target = argv[1], {"--data": [], "--fit": []}, None, None
    i = 2
    while i < len(argv):
        if argv[i] in lists:
            target = argv[i]
        elif argv[i] == "--title":
            title = argv[i + 1]
            i += 1
        elif target is None:
            print("plot_fit.py: give --data or --fit before file names", file=sys.stderr)
            return 2
        else:
            lists[target].append(argv[i])
        i += 1

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    colours = {}

    def colour(theta):
        return colours.setdefault(theta, cycle[len(colours) % len(cycle)])

    def theta_of(header):
        return float(header.get("theta_deg", "nan"))

    data = sorted((read_profile(p) for p in lists["--data"]), key=lambda hc: theta_of(hc[0]))
    fits = sorted((read_profile(p) for p in lists["--fit"]), key=lambda hc: theta_of(hc[0]))
    for h, c in data:
        theta = theta_of(h)
        kind = h.get("source", "data") + (" (synthetic)" if h.get("synthetic") == "true" else "")
        for ax, key in zip(axes, ("sigma_nn", "sigma_tn")):
            err = c.get(key + "_err")
            ax.errorbar(c["t_over_h"], c[key], yerr=err, fmt="o", ms=2.2, lw=0.5, color=colour(theta),
                        alpha=0.75, label=f"{kind}, theta = {theta:g}")
    for h, c in fits:
        theta = theta_of(h)
        for ax, key in zip(axes, ("sigma_nn", "sigma_tn")):
            ax.plot(c["t_over_h"], c[key], "-", lw=1.6, color=colour(theta),
                    label=f"fit ({h.get('source', 'model')}), theta = {theta:g}")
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
