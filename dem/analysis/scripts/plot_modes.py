#!/usr/bin/env python3
"""Figure of `dem-layer modes` (paper Fig. 5).

usage: plot_modes.py OUT.png SUMMARY.csv DIR...

Left: cumulative density of states Q(omega) of each snapshot (one folder with
modes.csv each), coloured by alpha.  Middle: D(omega) (dos.csv).  Right, when
the response was decomposed: c_i^2 cumulated over modes in ascending frequency
with the 70 % line, and n70, omega70 versus alpha from SUMMARY.csv when there
are several snapshots.  The PNG is written to a temporary and renamed.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "fem", "io", "scripts"))
from granular_tables import plt, read_table, save  # noqa: E402
from matplotlib.ticker import FuncFormatter  # noqa: E402


def mantissa(x):
    """The leading digit of a positive tick value (3 for 0.03)."""
    return round(x / 10 ** math.floor(math.log10(x)))


def main(argv):
    if len(argv) < 4 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 and argv[1] in ("-h", "--help") else 2
    out, summary_path, dirs = argv[1], argv[2], argv[3:]
    _, summary = read_table(summary_path)
    with_response = any(float(r["n70"]) > 0 for r in summary)
    scan = len(summary) > 1 and with_response
    ncol = 2 + with_response + scan
    fig, axes = plt.subplots(1, ncol, figsize=(4.2 * ncol, 4), constrained_layout=True)
    alphas = [float(r["alpha_deg"]) for r in summary]
    lo, hi = min(alphas), max(alphas)
    cmap = plt.get_cmap("viridis")
    for d, r in zip(dirs, summary):
        colour = cmap(0.0 if hi == lo else (float(r["alpha_deg"]) - lo) / (hi - lo))
        label = f"alpha = {float(r['alpha_deg']):g} deg"
        header, modes = read_table(os.path.join(d, "modes.csv"))
        omega = [float(m["omega"]) for m in modes]
        axes[0].plot(omega, [float(m["Q"]) for m in modes], color=colour, label=label)
        _, dos = read_table(os.path.join(d, "dos.csv"))
        axes[1].plot([0.5 * (float(x["omega_lo"]) + float(x["omega_hi"])) for x in dos], [float(x["D"]) for x in dos],
                     color=colour, label=label)
        if with_response and "c2_cumulative" in modes[0]:
            axes[2].plot(omega, [float(m["c2_cumulative"]) for m in modes], color=colour, label=label)
    axes[0].set_xscale("log")
    axes[0].set_xlabel("omega / omega0")
    axes[0].set_ylabel("Q(omega)")
    axes[0].legend(fontsize=8)
    axes[1].set_xlabel("omega / omega0")
    axes[1].set_ylabel("D(omega)")
    if with_response:
        axes[2].axhline(0.7, color="0.5", ls=":")
        axes[2].set_xscale("log")
        # Within a decade matplotlib labels every minor tick, and they overlap: keep 2 and 5.
        axes[2].xaxis.set_minor_formatter(FuncFormatter(lambda x, _: f"{x:g}" if mantissa(x) in (2, 5) else ""))
        axes[2].set_xlabel("omega / omega0")
        axes[2].set_ylabel("sum of c_i^2 below omega")
    if scan:
        sel = sorted([r for r in summary if float(r["n70"]) > 0], key=lambda r: float(r["alpha_deg"]))
        a = [float(r["alpha_deg"]) for r in sel]
        axes[3].plot(a, [float(r["n70"]) for r in sel], "o-", label="n70")
        axes[3].set_xlabel("alpha (deg)")
        axes[3].set_ylabel("n70")
        twin = axes[3].twinx()
        twin.plot(a, [float(r["omega70"]) for r in sel], "s--", color="tab:red", label="omega70")
        twin.set_ylabel("omega70 / omega0", color="tab:red")
    save(fig, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
