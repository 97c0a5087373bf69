#!/usr/bin/env python3
"""Figures of a granular-study report, from the stage outputs listed in SOURCES.csv
(written by `granular-study report`; rows kind,preparation,alpha_deg,model,path,label).

usage: study_figures.py SOURCES.csv FIGDIR

Writes into FIGDIR, for what the sources hold: critical.png (static fraction
versus alpha), fig1_profiles.png (profiles and fit at two theta, Fig. 1),
fig3_moduli.png (G/E1, E2/E1, nu21, tau versus alpha, Fig. 3), fig3_graded.png
(chi2/dof of the homogeneous and the graded fit, the grading's parameters), compare_moduli.png
(the same for this study and those of 'report/compare with'; both with the
jackknife errors of the rows of kind 'jackknife' where a study has them), fig4_micro.png
and fig4_fabric_<preparation>.png (Fig. 4), fig4_fabric_axis.png (the fitted stiff
axis tau beside the axis of most contacts, theta2 of the micro stage), fig5_modes.png and fig5_n70.png (Fig. 5).  The
project's own figure scripts draw them (fem/io/scripts/plot_profiles.py,
fit/scripts/plot_scan.py, dem/analysis/scripts/plot_micro.py and
plot_modes.py); every PNG is written to a temporary and renamed.
"""
import glob
import math
import os
import shutil
import sys

TOP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")
for sub in (("fem", "io", "scripts"), ("fit", "scripts"), ("dem", "analysis", "scripts")):
    sys.path.insert(0, os.path.join(TOP, *sub))
from granular_tables import TableError, plt, read_table, save  # noqa: E402
import plot_micro  # noqa: E402
import plot_modes  # noqa: E402
import plot_profiles  # noqa: E402
import plot_scan  # noqa: E402


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


def write_table(path, header, rows):
    columns = list(rows[0].keys())
    with open(path, "w", encoding="utf-8") as f:
        for k, v in header.items():
            f.write(f"# {k}: {v}\n")
        f.write(",".join(columns) + "\n")
        for r in rows:
            f.write(",".join(r[c] for c in columns) + "\n")


def critical(sources, figdir):
    rows = [s for s in sources if s["kind"] == "critical"]
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    for s in rows:
        header, scan = read_table(s["path"])
        alpha = [num(r["alpha_deg"]) for r in scan]
        frac = [num(r["fraction_static"]) for r in scan]
        err = [math.sqrt(f * (1 - f) / max(num(r["realizations"]), 1)) for f, r in zip(frac, scan)]
        line = ax.errorbar(alpha, frac, yerr=err, marker="o", capsize=3, label=f"{s['preparation']} ({header.get('grains', '?')} grains)")
        ac = num(header.get("alpha_c_deg"))
        if math.isfinite(ac):
            ax.axvline(ac, color=line[0].get_color(), ls="--", label=f"alpha_c = {ac:.2f} deg ({s['preparation']})")
    ax.set_xlabel("alpha (deg)")
    ax.set_ylabel("fraction of static layers")
    ax.set_ylim(-0.05, 1.05)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, os.path.join(figdir, "critical.png"))


def nearest(values, target):
    return min(values, key=lambda v: abs(v - target))


def figure1(sources, header, figdir):
    fitted = [s for s in sources if s["kind"] == "fitted"]
    if not fitted:
        return
    preps = sorted({s["preparation"] for s in fitted}, key=lambda p: (p != "GG", p))
    sel = [s for s in fitted if s["preparation"] == preps[0]]
    alpha = nearest([num(s["alpha_deg"]) for s in sel], num(header.get("figure1_alpha", "10")))
    fit_dir = [s for s in sel if num(s["alpha_deg"]) == alpha][0]["path"]
    ens = [s for s in sources if s["kind"] == "ensemble" and s["preparation"] == preps[0] and num(s["alpha_deg"]) == alpha]
    if not ens:
        return
    data_files = sorted(glob.glob(os.path.join(ens[0]["path"], "profile_theta*.csv")))
    thetas = {num(read_table(p)[0]["theta_deg"]): p for p in data_files}
    wanted = [num(t) for t in header.get("figure1_theta", "-60 60").split()]
    chosen = sorted({nearest(list(thetas), t) for t in wanted})
    data = [thetas[t] for t in chosen]
    model = [os.path.join(fit_dir, os.path.basename(p)) for p in data]
    model = [m for m in model if os.path.exists(m)]
    title = f"{preps[0]}, alpha = {alpha:g} deg: ensemble profiles and the fitted orthotropic layer"
    plot_profiles.main(["plot_profiles.py", os.path.join(figdir, "fig1_profiles.png")] + data + ["--model"] + model
                       + ["--title", title])


def errors_of(sources, preparation, label):
    """The jackknife table of a study's fit of one preparation (rows kind
    'jackknife', the study named by label, empty for this one), or None."""
    rows = [s for s in sources if s["kind"] == "jackknife" and s["preparation"] == preparation
            and s.get("label", "") == label]
    return rows[0]["path"] if rows else None


def with_errors(table, preparation, label, sources):
    errors = errors_of(sources, preparation, label)
    return (["--errors", errors] if errors else []) + [table]


def figure3(sources, figdir):
    args = []
    for s in sorted(sources, key=lambda s: s["preparation"]):
        if s["kind"] == "scan":
            args += with_errors(s["path"], s["preparation"], "", sources)
    if args:
        plot_scan.main(["plot_scan.py", os.path.join(figdir, "fig3_moduli.png")] + args)


def compare(sources, figdir):
    rows = [s for s in sources if s["kind"] == "compare"]
    if rows:
        args = []
        for s in rows:
            args += ["--label", s.get("label", "")] + with_errors(s["path"], s["preparation"], s.get("label", ""),
                                                                  sources)
        plot_scan.main(["plot_scan.py", os.path.join(figdir, "compare_moduli.png")] + args)


def figure4(sources, figdir):
    micro = [s for s in sources if s["kind"] == "micro"]
    if not micro:
        return
    work = os.path.join(figdir, "fig4_data")
    os.makedirs(work, exist_ok=True)
    summary = []
    for s in sorted(micro, key=lambda s: (s["preparation"], num(s["alpha_deg"]))):
        summary += read_table(os.path.join(s["path"], "micro_summary.csv"), plot_micro.SUMMARY_COLUMNS)[1]
    write_table(os.path.join(work, "micro_summary.csv"), {"kind": "micro-summary"}, summary)
    plot_micro.versus_alpha(work, summary)
    shutil.move(os.path.join(work, "micro_alpha.png"), os.path.join(figdir, "fig4_micro.png"))
    # Polar plots, one figure per preparation: its smallest, a middle and its largest alpha.
    for prep in sorted({s["preparation"] for s in micro}):
        sel = sorted([s for s in micro if s["preparation"] == prep], key=lambda s: num(s["alpha_deg"]))
        angles = []
        for s in {id(x): x for x in (sel[0], sel[len(sel) // 2], sel[-1])}.values():
            angles += read_table(os.path.join(s["path"], "micro_angles.csv"))[1]
        write_table(os.path.join(work, "micro_angles.csv"), {"kind": "micro-angles"}, angles)
        plot_micro.fabric(work, summary)
        shutil.move(os.path.join(work, "micro_fabric.png"), os.path.join(figdir, f"fig4_fabric_{prep}.png"))
    shutil.rmtree(work)


def fabric_axis(micro_dir):
    """The axis of most contact normals (deg from n toward +t, as tau): each
    packing's theta2 as a deviation, modulo 180, from the axis of the mean
    moments; mean and standard error (the report's table computes the same)."""
    _, summary = read_table(os.path.join(micro_dir, "micro_summary.csv"))
    axis = 0.5 * math.degrees(math.atan2(num(summary[0]["mean_sin2"]), num(summary[0]["mean_cos2"])))
    path = os.path.join(micro_dir, "micro_snapshots.csv")
    if not os.path.exists(path):
        return axis, float("nan")
    dev = [num(r["theta2_deg"]) - axis for r in read_table(path)[1]]
    m, e = mean_error([d - 180 * round(d / 180) for d in dev])
    return axis + m, e


def figure_fabric_axis(sources, figdir):
    """tau (the fit, jackknife errors where computed) beside the fabric axis (micro) versus alpha."""
    micro = [s for s in sources if s["kind"] == "micro"]
    fits = {s["preparation"]: s["path"] for s in sources if s["kind"] == "scan"}
    errors = {s["preparation"]: s["path"] for s in sources if s["kind"] == "jackknife" and not s.get("label")}
    if not micro or not fits:
        return
    fig, ax = plt.subplots(figsize=(6.5, 4.3), constrained_layout=True)
    for prep in sorted(fits, key=lambda p: (p != "GG", p)):
        s = plot_scan.series(fits[prep], errors.get(prep)).get(prep)
        if not s:
            continue
        line = ax.errorbar(s["alpha"], s["tau_deg"], yerr=s["tau_deg_err"], fmt="o-", ms=4, capsize=2,
                           label=f"{prep}: stiff axis tau (fit)")
        sel = sorted([m for m in micro if m["preparation"] == prep], key=lambda m: num(m["alpha_deg"]))
        if sel:
            axes = [fabric_axis(m["path"]) for m in sel]
            ax.errorbar([num(m["alpha_deg"]) for m in sel], [a for a, _ in axes], yerr=[e for _, e in axes], fmt="s--",
                        ms=4, capsize=2, mfc="white", color=line[0].get_color(),
                        label=f"{prep}: axis of most contacts theta2 (micro)")
    ax.set_xlabel("alpha (deg)")
    ax.set_ylabel("angle from n toward +t (deg)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, os.path.join(figdir, "fig4_fabric_axis.png"))


def mean_error(values):
    v = [x for x in values if math.isfinite(x)]
    if not v:
        return float("nan"), float("nan")
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, 0.0
    return m, math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v))


def figure5(sources, figdir):
    modes = sorted([s for s in sources if s["kind"] == "modes"], key=lambda s: (s["preparation"], num(s["alpha_deg"])))
    if not modes:
        return
    # Spectra: the first packing of each alpha of the first preparation.
    prep = sorted({s["preparation"] for s in modes}, key=lambda p: (p != "GG", p))[0]
    rows, dirs = [], []
    for s in [s for s in modes if s["preparation"] == prep]:
        header, summary = read_table(os.path.join(s["path"], "modes_summary.csv"))
        if not summary:
            continue
        first = summary[0]
        sub = s["path"] if os.path.exists(os.path.join(s["path"], "modes.csv")) else os.path.join(
            s["path"], os.path.splitext(os.path.basename(first["file"]))[0])
        rows.append(first)
        dirs.append(sub)
    if rows:
        work = os.path.join(figdir, "fig5_summary.csv")
        write_table(work, {"kind": "vibration-modes-summary"}, rows)
        plot_modes.main(["plot_modes.py", os.path.join(figdir, "fig5_modes.png"), work] + dirs)
        os.remove(work)
    # n70 and omega70 versus alpha with standard errors over packings.
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.8), constrained_layout=True)
    for p in sorted({s["preparation"] for s in modes}):
        alpha, n70, w70 = [], [], []
        for s in [s for s in modes if s["preparation"] == p]:
            _, summary = read_table(os.path.join(s["path"], "modes_summary.csv"))
            ok = [r for r in summary if num(r["n70"]) > 0]
            if ok:
                alpha.append(num(s["alpha_deg"]))
                n70.append(mean_error([num(r["n70"]) for r in ok]))
                w70.append(mean_error([num(r["omega70"]) for r in ok]))
        if alpha:
            a1.errorbar(alpha, [m for m, _ in n70], yerr=[e for _, e in n70], marker="o", capsize=3, label=p)
            a2.errorbar(alpha, [m for m, _ in w70], yerr=[e for _, e in w70], marker="s", capsize=3, label=p)
    a1.axhline(20, color="0.6", ls=":", label="paper: about 20")
    a1.set_ylabel("n70 (modes holding 70 % of the response)")
    a2.set_ylabel("omega70 / omega0")
    a2.axhline(0.3, color="0.6", ls=":", label="paper: about 0.3 at alpha = 0")
    for ax in (a1, a2):
        ax.set_xlabel("alpha (deg)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    save(fig, os.path.join(figdir, "fig5_n70.png"))


def figure_graded(sources, figdir):
    """fig3_graded.png: chi2/dof of the homogeneous and the graded fit, and the
    grading's parameters versus alpha (rows of kind 'graded'): the stated
    error as a bar, and the profile interval (orthofit --profile) as a band
    where the table has one."""
    rows = [s for s in sources if s["kind"] == "graded"]
    if not rows:
        return
    tables = [(s["preparation"], read_table(s["path"])) for s in rows]
    standard = {"alpha_deg", "preparation", "G_over_E1", "E2_over_E1", "nu21", "tau_deg", "chi2_per_dof",
                "n_points", "model", "load_depth_over_h", "homogeneous_chi2_per_dof"}
    extras = sorted({c for _, (_, t) in tables for c in (t[0] if t else {})
                     if c not in standard and not c.endswith("_err") and not c.startswith("corr_")
                     and "_profile_" not in c})
    # Panels two by two; one legend for the figure: every family's colour is
    # the same in every panel, and each panel holds only some of them.
    columns = min(2, 1 + len(extras))
    panel_rows = -(-(1 + len(extras)) // columns)
    fig = plt.figure(figsize=(6.5 * columns, 4.2 * panel_rows + 1.4), constrained_layout=True)
    layout = fig.add_gridspec(panel_rows + 1, columns, height_ratios=[4.2] * panel_rows + [1.0])
    axes = [fig.add_subplot(layout[i // columns, i % columns]) for i in range(1 + len(extras))]
    legend_axis = fig.add_subplot(layout[panel_rows, :])
    legend_axis.axis("off")
    homogeneous_drawn = set()
    handles, labels = [], []
    for prep, (header, t) in tables:
        t = sorted(t, key=lambda r: num(r["alpha_deg"]))
        alpha = [num(r["alpha_deg"]) for r in t]
        label = f"{prep}, {header.get('grading', '?')}"
        line, = axes[0].plot(alpha, [num(r["chi2_per_dof"]) for r in t], marker="s")
        handles.append(line)
        labels.append(label)
        if prep not in homogeneous_drawn:  # the same homogeneous fit beside every family of a preparation
            homogeneous_drawn.add(prep)
            h, = axes[0].plot(alpha, [num(r["homogeneous_chi2_per_dof"]) for r in t], color="black",
                              marker="o" if len(homogeneous_drawn) == 1 else "^", mfc="white",
                              ls="--" if len(homogeneous_drawn) == 1 else "-.")
            handles.append(h)
            labels.append(f"{prep}, homogeneous")
        for ax, e in zip(axes[1:], extras):
            if not t or e not in t[0]:
                continue  # another family's parameter
            ax.errorbar(alpha, [num(r[e]) for r in t], yerr=[num(r.get(e + "_err")) for r in t], marker="s",
                        capsize=3, color=line.get_color())
            if e + "_profile_low" in t[0]:
                ax.fill_between(alpha, [num(r[e + "_profile_low"]) for r in t], [num(r[e + "_profile_high"]) for r in t],
                                color=line.get_color(), alpha=0.2, lw=0)
    axes[0].set_ylabel("chi2 / dof")
    axes[0].axhline(1, color="0.6", ls=":")
    units = {"surface_ratio": " r (surface / base moduli)", "surface_rotation_deg": " (surface - base axis)",
             "surface_anisotropy_ratio": " (surface / base ln(E1/E2))"}
    homogeneous_value = {"surface_ratio": 1, "surface_rotation_deg": 0, "surface_anisotropy_ratio": 1}
    for ax, e in zip(axes[1:], extras):
        ax.set_ylabel(e + units.get(e, ""))
        if e in homogeneous_value:
            ax.axhline(homogeneous_value[e], color="0.6", ls=":")
    for ax in axes[:1 + len(extras)]:
        ax.set_xlabel("alpha (deg)")
        ax.grid(alpha=0.3)
    fig.suptitle("graded fits: bars the stated errors, bands the profile intervals, dotted the homogeneous layer",
                 fontsize=10)
    legend_axis.legend(handles, labels, loc="center", ncol=min(5, len(labels)), fontsize=8, frameon=False)
    save(fig, os.path.join(figdir, "fig3_graded.png"))


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 and argv[1] in ("-h", "--help") else 2
    header, sources = read_table(argv[1])
    figdir = argv[2]
    os.makedirs(figdir, exist_ok=True)
    # A figure whose tables lack a column is left out in one line; the others are still drawn.
    failed = 0
    for figure in (critical, lambda s, d: figure1(s, header, d), figure3, figure_graded, compare, figure_fabric_axis,
                   figure4, figure5):
        try:
            figure(sources, figdir)
        except TableError as e:
            print(f"study_figures: a figure not drawn: {e}", file=sys.stderr)
            failed += 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
