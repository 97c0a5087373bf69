#!/usr/bin/env python3
"""Figures of `dem-layer micro` (paper Fig. 4a, 4b): from the tables in DIR.

usage: plot_micro.py DIR

Writes DIR/micro_fabric.png (polar contact-angle distributions with the
4th-order Fourier fit, lobe and gap directions, one panel per preparation and
alpha), DIR/micro_alpha.png (Z, Z*, <|ft|/(mu fn)> and phi versus alpha) and
DIR/micro_profiles.png (phi and Z versus height).  PNGs are written to a
temporary and renamed.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "fem", "io", "scripts"))
from granular_tables import plt, read_table, save  # noqa: E402


# The columns of micro_summary.csv that the figures read.
SUMMARY_COLUMNS = tuple(c + e for c in ("phi", "Z", "Z_star", "mobilisation") for e in ("", "_err")) + (
    "mean_cos2", "mean_sin2", "mean_cos4", "mean_sin4", "lobe1_deg", "lobe2_deg", "gap1_deg", "gap2_deg")


def num(x):
    return float(x)


def fabric(directory, summary):
    _, rows = read_table(os.path.join(directory, "micro_angles.csv"))
    groups = sorted({(r["preparation"], num(r["alpha_deg"])) for r in rows}, key=lambda g: (g[0], g[1]))
    n = len(groups)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 4.2), subplot_kw={"projection": "polar"}, squeeze=False,
                             constrained_layout=True)
    for ax, (prep, alpha) in zip(axes[0], groups):
        sel = [r for r in rows if r["preparation"] == prep and num(r["alpha_deg"]) == alpha]
        # angle from n (up), positive toward +t: polar theta measured from the
        # top, clockwise when +t points right.
        ax.set_theta_zero_location("N")
        ax.set_theta_direction(-1)
        a = [math.radians(num(r["angle_deg"])) for r in sel]
        d = [num(r["density"]) for r in sel]
        width = 2 * math.pi / len(sel)
        ax.bar(a, d, width=width, color="0.8", edgecolor="0.5", linewidth=0.5)
        s = [x for x in summary if x["preparation"] == prep and num(x["alpha_deg"]) == alpha]
        s = s[0] if s else None
        if s:  # the 4th-order fit of the mean moments, on a fine grid
            m = [num(s[k]) for k in ("mean_cos2", "mean_sin2", "mean_cos4", "mean_sin4")]
            fa = [2 * math.pi * k / 720 - math.pi for k in range(721)]
            fit = [(1 + 2 * (m[0] * math.cos(2 * t) + m[1] * math.sin(2 * t) + m[2] * math.cos(4 * t)
                             + m[3] * math.sin(4 * t))) / (2 * math.pi) for t in fa]
        else:
            fa, fit = a, [num(r["fourier_fit"]) for r in sel]
        ax.plot(fa, fit, "k-", lw=1.5)
        rmax = max(d + fit) * 1.15
        if s:
            for key, colour in (("lobe1_deg", "tab:red"), ("lobe2_deg", "tab:orange"),
                                ("gap1_deg", "tab:blue"), ("gap2_deg", "tab:cyan")):
                v = num(s[key])
                if math.isnan(v):
                    continue
                for t in (v, v + 180):
                    ax.annotate("", xy=(math.radians(t), rmax), xytext=(0, 0),
                                arrowprops=dict(arrowstyle="->", color=colour, lw=1.2))
        ax.set_ylim(0, rmax)
        ax.set_yticklabels([])
        ax.set_title(f"{prep}  alpha = {alpha:g} deg", fontsize=9)
    save(fig, os.path.join(directory, "micro_fabric.png"))


def versus_alpha(directory, summary):
    # One panel per quantity: on a shared axis phi (0.82) and the mobilisation (0.25) flatten each other.
    fig, (ax, ax_m, ax_phi) = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
    for prep in sorted({r["preparation"] for r in summary}):
        sel = sorted([r for r in summary if r["preparation"] == prep], key=lambda r: num(r["alpha_deg"]))
        alpha = [num(r["alpha_deg"]) for r in sel]

        def col(name):
            return [num(r[name]) for r in sel], [0 if math.isnan(num(r[name + "_err"])) else num(r[name + "_err"]) for r in sel]

        z, ze = col("Z")
        zs, zse = col("Z_star")
        ax.errorbar(alpha, z, ze, marker="o", capsize=2, label=f"Z ({prep})")
        ax.errorbar(alpha, zs, zse, marker="s", capsize=2, label=f"Z* ({prep})")
        m, me = col("mobilisation")
        ax_m.errorbar(alpha, m, me, marker="^", capsize=2, label=prep)
        p, pe = col("phi")
        ax_phi.errorbar(alpha, p, pe, marker="d", capsize=2, label=prep)
    ax.axhline(3, color="0.6", ls=":", label="Z_iso = 3")
    ax.set_ylabel("coordination (bulk)")
    ax_m.set_ylabel("friction mobilisation <|ft| / (mu fn)> (bulk)")
    ax_phi.set_ylabel("volume fraction phi (bulk)")
    for a in (ax, ax_m, ax_phi):
        a.set_xlabel("alpha (deg)")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    save(fig, os.path.join(directory, "micro_alpha.png"))


def fabric_by_height(c2, s2):
    """a2 and theta2 (deg) of P(a) = [1 + a2 cos 2(a - theta2)] / 2 pi from
    <cos 2a> and <sin 2a> (value, error) per height, errors propagated."""
    a2, theta2 = {}, {}
    for y in sorted(set(c2) & set(s2)):
        (c, ec), (s, es) = c2[y], s2[y]
        r2 = c * c + s * s
        if r2 == 0:
            continue
        a2[y] = (2 * math.sqrt(r2), 2 * math.hypot(c * ec, s * es) / math.sqrt(r2))
        theta2[y] = (0.5 * math.degrees(math.atan2(s, c)), 0.5 * math.degrees(math.hypot(s * ec, c * es) / r2))
    return a2, theta2


def profiles(directory):
    _, rows = read_table(os.path.join(directory, "micro_profiles.csv"))
    # The contacts by height: mobilisation and fabric, then the fraction
    # beyond 0.9 (samples written before they were kept lack them).
    def kept(q):
        return any(r["quantity"] == q and not math.isnan(num(r["mean"])) for r in rows)
    panels = ("phi", "Z") + (("mobilisation", "a2", "theta2") if kept("fabric_c2") else ()) + (
        ("above_0.9",) if kept("above_0.9") else ())
    cols = min(3, len(panels))
    rows_of_panels = -(-len(panels) // cols)
    fig, grid = plt.subplots(rows_of_panels, cols, figsize=(4.5 * cols, 4.5 * rows_of_panels), sharey=True,
                             constrained_layout=True, squeeze=False)
    axes = grid.ravel()[:len(panels)]
    for ax in grid.ravel()[len(panels):]:
        ax.set_visible(False)
    for (prep, alpha) in sorted({(r["preparation"], num(r["alpha_deg"])) for r in rows}):
        def column(q):
            sel = [r for r in rows if r["preparation"] == prep and num(r["alpha_deg"]) == alpha and r["quantity"] == q]
            return {0.5 * (num(r["y_lo_over_d"]) + num(r["y_hi_over_d"])): (num(r["mean"]), num(r["err"])) for r in sel}
        a2, theta2 = fabric_by_height(column("fabric_c2"), column("fabric_s2"))
        for ax, q in zip(axes, panels):
            values = {"a2": a2, "theta2": theta2}.get(q) or column(q)
            y = sorted(values)
            errors = [values[k][1] for k in y]
            ax.errorbar([values[k][0] for k in y], y, xerr=None if all(math.isnan(e) for e in errors) else errors,
                        marker=".", capsize=2, label=f"{prep} {alpha:g} deg")
    labels = {"phi": "phi", "Z": "Z", "mobilisation": "mobilisation |ft| / (mu fn)", "a2": "fabric anisotropy a2 of the bin's contacts",
              "theta2": "axis of most contacts theta2 (deg from n toward +t)",
              "above_0.9": "fraction of contacts with |ft| / (mu fn) > 0.9"}
    for ax, q in zip(axes, panels):
        ax.set_xlabel(labels[q])
        ax.grid(alpha=0.3)
    for row in grid:
        row[0].set_ylabel("height above base (<d>)")
    axes[-1].legend(fontsize=8)
    save(fig, os.path.join(directory, "micro_profiles.png"))


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) == 2 else 2
    directory = argv[1]
    _, summary = read_table(os.path.join(directory, "micro_summary.csv"), SUMMARY_COLUMNS)
    fabric(directory, summary)
    versus_alpha(directory, summary)
    profiles(directory)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
