#!/usr/bin/env python3
"""Plot stress-response profiles (fem/io/FORMATS.md CSV), like Fig. 1 of Atman et al.:
one panel for sigma_nn and one for sigma_tn, every theta in its own colour.

usage: plot_profiles.py OUT.png DATA.csv... [--model MODEL.csv...] [--title TEXT]

DATA files are drawn as points (with error bars when they have *_err columns),
MODEL files (continuum predictions, fits) as lines, matched to the data by
theta_deg.  The PNG is written to a temporary and renamed, never left partial.
"""
import sys

from matplotlib.lines import Line2D

from granular_tables import plt, read_profile, save


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 and argv[1] in ("-h", "--help") else 2
    out, files, title, target = argv[1], {"data": [], "model": []}, None, "data"
    i = 2
    while i < len(argv):
        if argv[i] == "--model":
            target = "model"
        elif argv[i] == "--title":
            title = argv[i + 1]
            i += 1
        else:
            files[target].append(argv[i])
        i += 1

    def theta_of(profile):
        return float(profile[0].get("theta_deg", "nan"))

    data = sorted((read_profile(p) for p in files["data"]), key=theta_of)
    model = sorted((read_profile(p) for p in files["model"]), key=theta_of)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    colours = {}

    def colour(theta):
        return colours.setdefault(theta, cycle[len(colours) % len(cycle)])

    # The legend names each theta's colour once, and each source's style once
    # (points: data, lines: model), so that it stays small beside the peaks.
    styles = {}
    for h, c in data:
        theta = theta_of((h, c))
        kind = h.get("source", "data") + (" (synthetic)" if h.get("synthetic") == "true" else "")
        styles.setdefault(kind, "o")
        for ax, key in zip(axes, ("sigma_nn", "sigma_tn")):
            err = c.get(key + "_err")
            ax.errorbar(c["t_over_h"], c[key], yerr=err if err and any(err) else None, fmt="o", ms=2.2,
                        lw=0.5, color=colour(theta), alpha=0.75)
    for h, c in model:
        theta = theta_of((h, c))
        # Fitted profiles name the data they fit (fit_of); other models their source.
        styles.setdefault(("fit, " if "fit_of" in h else "") + h.get("source", "model"), "-")
        for ax, key in zip(axes, ("sigma_nn", "sigma_tn")):
            ax.plot(c["t_over_h"], c[key], "-", lw=1.6, color=colour(theta))
    for ax, name in zip(axes, (r"$\sigma_{nn} h / F_0$", r"$\sigma_{tn} h / F_0$")):
        ax.set_xlabel(r"$t / h$")
        ax.set_ylabel(name)
        ax.axhline(0, color="0.6", lw=0.5)
        ax.grid(alpha=0.3)
    axes[0].legend(handles=[Line2D([], [], color=c, lw=1.6, label=f"theta = {t:g}") for t, c in colours.items()],
                   fontsize=7, loc="upper left")
    axes[1].legend(handles=[Line2D([], [], color="0.3", ls="none" if m == "o" else "-", marker=m if m == "o" else None,
                                   ms=3, label=kind) for kind, m in styles.items()], fontsize=7, loc="upper left")
    if title:
        fig.suptitle(title, fontsize=9)
    save(fig, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
