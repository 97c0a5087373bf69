#!/usr/bin/env python3
"""The stiffness inside the layer by band of height (written by
`local-stiffness`): the nearest orthotropic material of each band, DEM with
its jackknife errors (points) and, where the folder has continuum_control.csv,
the fitted homogeneous layer seen through the same kernel (dashed): what the
kernel cut by the base and the surface does alone.  Several folders (e.g. one
per alpha) share the panels, one colour each.

usage: plot_local_stiffness.py OUT.png DIR [DIR ...]

The PNG is written to a temporary and renamed, never left partial.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "fem", "io", "scripts"))
from granular_tables import TableError, plt, read_table, save  # noqa: E402

PANELS = (("tau_deg", r"$\tau$ (deg from $n$)"), ("E2_over_E1", r"$E_2/E_1$"), ("G_over_E1", r"$G/E_1$"),
          ("nu21", r"$\nu_{21}$"), ("E1", r"$E_1$ / its value in the band nearest $n = h/2$"), ("relative_residual",
                                                                               r"$|\sigma - C\varepsilon|/|\sigma|$"))


def column(rows, key):
    return [float(r[key]) for r in rows]


def relative_to_middle(rows, values):
    """E1 divided by its value in the band nearest n/h = 0.5 (the lower of two as near; units differ
    between DEM and control)."""
    mid = min(range(len(rows)), key=lambda i: abs(float(rows[i]["n_mid"]) - 0.5))
    return [v / values[mid] for v in values]


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 else 2
    out, folders = argv[1], argv[2:]
    fig, axes = plt.subplots(2, 3, figsize=(12, 7.5), sharey=True)
    axes = axes.ravel()
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, folder in enumerate(folders):
        try:
            header, rows = read_table(os.path.join(folder, "local_stiffness.csv"), [p for p, _ in PANELS])
        except (OSError, TableError) as e:
            print(f"plot_local_stiffness.py: {e}", file=sys.stderr)
            return 1
        control_path = os.path.join(folder, "continuum_control.csv")
        control = read_table(control_path)[1] if os.path.exists(control_path) else []
        colour = colours[k % len(colours)]
        n = column(rows, "n_mid")
        label = (f"{header.get('preparation', '?')} {header.get('alpha_deg', '?')} deg, w {header.get('w_over_d', '?')}"
                 f" ({header.get('packings', '?')})")
        for ax, (key, name) in zip(axes, PANELS):
            values = column(rows, key)
            errors = column(rows, key + "_err") if key + "_err" in rows[0] else [0.0] * len(rows)
            if key == "E1":
                errors = [e / v * r for e, v, r in zip(errors, values, relative_to_middle(rows, values))]
                values = relative_to_middle(rows, values)
            errors = [0.0 if math.isnan(e) else e for e in errors]
            ax.errorbar(values, n, xerr=errors, fmt="o", ms=4, capsize=2, color=colour, label=label)
            if control:
                c = column(control, key)
                if key == "E1":
                    c = relative_to_middle(control, c)
                ax.plot(c, column(control, "n_mid"), "--", color=colour, lw=1.2,
                        label="fitted layer, same kernel" if k == 0 else None)
            ax.set_xlabel(name)
    for ax in axes[::3]:
        ax.set_ylabel("n/h (band centre)")
    axes[0].set_ylim(0, 1)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=min(len(labels), 5), fontsize=8, bbox_to_anchor=(0.5, 0.955))
    fig.suptitle("Local stiffness by height from the coarse-grained fields, kernel w in <d> "
                 "(points: DEM, jackknife errors; dashed: the fitted homogeneous layer through the same kernel)",
                 fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.92))
    save(fig, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
