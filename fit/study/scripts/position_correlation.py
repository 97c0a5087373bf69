#!/usr/bin/env python3
"""Correlation between the load positions of one packing, and the ensemble
size it calls for.

Reads the realization records of one or more `dem-layer ensemble` folders
(OUT/realizations/r*.txt), coarse-grains every accepted response exactly as
the profile builder does (Gaussian of standard deviation w, t measured from
the load point, in units of the ensemble's mean h) and, for each theta, takes
sigma_nn h / F0 at the peak of the ensemble mean.  A one-way random-effects
analysis of variance over packings splits the variance of one response into
a between-packing part s_b^2 (what all positions of a packing share) and a
within-packing part s_w^2; the intra-packing correlation is
rho = s_b^2 / (s_b^2 + s_w^2), and the standard error of a mean over P
packings of K positions is sqrt((s_b^2 + s_w^2 / K) / P).

From the largest variance found and the costs of one preparation and one
response it prints, for each K up to the most positions a packing takes,
the packings P that reach the target error and their CPU time.

    position_correlation.py data/dem/GG_alpha00 data/dem/GG_alpha10 ... \
        [--target 0.002] [--prep-seconds 36.5] [--response-seconds 0.21] [--check]

--check compares the recomputed mean and standard error at every grid point
with the folder's profile_theta*.csv (written by dem-layer) and exits 1 if
they differ by more than 1e-9 of the peak.
"""
import argparse
import glob
import math
import os
import random
import sys

import numpy as np


def read_record(path):
    """(header dict, [response dicts]) of one realization record."""
    header, responses = {}, []
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    complete = False
    base = None  # the base line (records of earlier builds carry base_t in every row)
    while i < len(lines):
        line = lines[i]
        i += 1
        if line.startswith("# "):
            key, _, value = line[2:].partition(": ")
            header[key] = value
            continue
        if line == "end":
            complete = True
            break
        if not line:
            continue
        w = line.split()
        if w[0] == "base":
            base = [float(t) for t in w[2:]]
            continue
        if w[0] != "response":
            sys.exit(f"{path}: bad response line '{line}'")
        r = {"theta": float(w[1]), "load_t": float(w[2]), "ok": w[4] == "1"}
        if r["ok"]:
            n = int(w[8])
            rows = np.array([lines[k].split() for k in range(i, i + n)], dtype=float).reshape(n, -1)
            i += n
            # rows are (dfx, dfy) with the base line, (t, dfx, dfy) in records of earlier builds
            r["t"] = np.array(base[:n]) if base is not None else rows[:, 0]
            r["dfy"] = rows[:, -1]
        responses.append(r)
    if not complete:
        sys.exit(f"{path}: incomplete record")
    return header, responses


def read_ensemble(folder):
    files = sorted(glob.glob(os.path.join(folder, "realizations", "r*.txt")))
    if not files:
        sys.exit(f"{folder}: no realization records in {folder}/realizations")
    records = [read_record(p) for p in files]
    return [(h, r) for h, r in records if h.get("status") == "static"]


def grid_of(width, h, spacing):
    """The profile builder's grid, t / h, over one period (ProfileGrid::t_over_h)."""
    n = max(8, round(width / spacing))
    period = width / h
    return [-0.5 * period + i * period / n for i in range(n)], period


def remainder(x, period):
    """IEEE remainder of x by period, elementwise (math.remainder: the quotient rounded half to even)."""
    return x - period * np.round(x / period)


def kernel_shape(d, period, sigma):
    """Unnormalised periodic Gaussian at the offsets d (the nearest images)."""
    return sum(np.exp(-0.5 * (d + m * period) ** 2 / sigma**2) for m in (-1, 0, 1))


def sigma_nn(response, at, period, h, width, sigma, total):
    """sigma_nn h / F0 of one response at the grid values `at`, t / h
    (CoarseGrainingKernel::density, Gaussian; sigma = w / h).  The kernel's
    normalisation on the grid (`total`, the same for every x while the grid
    step is far below sigma) is kept, so the numbers agree to rounding; images
    beyond the nearest ones weigh exp(-(period / sigma)^2 / 2), nothing."""
    x = remainder(response["t"] - response["load_t"], width) / h
    weights = kernel_shape(remainder(at[:, None] - x[None, :], period), period, sigma)
    return -(weights @ response["dfy"]) / total


def anova(groups):
    """(mean, s_b^2, s_w^2) of the one-way random-effects model (unbalanced
    groups allowed; empty groups ignored).  s_b^2 is the unbiased moment
    estimate, negative when the packings scatter less than chance would make them."""
    groups = [g for g in groups if g]
    P = len(groups)
    N = sum(len(g) for g in groups)
    mean = sum(sum(g) for g in groups) / N
    means = [sum(g) / len(g) for g in groups]
    ssw = sum((y - m) ** 2 for g, m in zip(groups, means) for y in g)
    ssb = sum(len(g) * (m - mean) ** 2 for g, m in zip(groups, means))
    msw = ssw / (N - P)
    msb = ssb / (P - 1)
    n0 = (N - sum(len(g) ** 2 for g in groups) / N) / (P - 1)
    return mean, (msb - msw) / n0, msw


def pooled_rho(table, picks):
    """sum s_b^2 / sum (s_b^2 + s_w^2) over every (folder, theta), with the packings
    of each folder taken as picks[folder] (the same resampling for all its theta)."""
    b = w = 0.0
    for folder, groups in table:
        _, sb2, sw2 = anova([groups[i] for i in picks[folder]])
        b, w = b + sb2, w + sw2
    return b / (b + w)


def check_against_profiles(folder, theta, per_packing):
    """Mean over packings and standard error over packings, against profile_theta*.csv."""
    path = os.path.join(folder, "profile_theta%+04d.csv" % round(theta))
    if not os.path.exists(path):
        return f"{path}: missing"
    rows = np.array([l.split(",")[:3] for l in open(path) if l and l[0] not in "#t"], dtype=float)
    m = np.array([np.mean(pk, axis=0) for pk in per_packing])  # each packing's mean over its positions
    mean, err = m.mean(axis=0), m.std(axis=0, ddof=1) / math.sqrt(len(m))
    peak = np.abs(rows[:, 1]).max()
    return max(np.abs(mean - rows[:, 1]).max(), np.abs(err - rows[:, 2]).max()) / peak


def analyse(folder, w, spacing, check):
    """The peak statistics of one ensemble folder: (rows, positions that fit
    the layer, worst difference from its profile CSVs or None), one row per
    theta: theta, P packings, K mean positions per packing, t_peak (t / h),
    mean, s_b^2, s_w^2, se = the standard error of the mean over P packings of
    K positions, and groups (each packing's values at the peak)."""
    records = read_ensemble(folder)
    h = sum(float(hd["h"]) for hd, _ in records) / len(records)
    width = float(records[0][0]["width"])
    grid, period = grid_of(width, h, spacing)
    grid = np.array(grid)
    # the normalisation times the grid step, so that the sum rule holds on the grid
    total = kernel_shape(remainder(grid, period), period, w / h).sum() * period / len(grid)
    # every grid point for the check, else those within h of the load (the peak is there)
    points = np.arange(len(grid)) if check else np.flatnonzero(np.abs(grid) <= 1.0)
    rows, worst = [], 0.0 if check else None
    for theta in sorted({r["theta"] for _, rs in records for r in rs}):
        # one list per packing, empty when none of its responses at theta was accepted
        per_packing = [[sigma_nn(r, grid[points], period, h, width, w / h, total)
                        for r in rs if r["ok"] and r["theta"] == theta] for _, rs in records]
        if check:
            c = check_against_profiles(folder, theta, [pk for pk in per_packing if pk])
            if isinstance(c, str):
                sys.exit(c)
            worst = max(worst, c)
        mean_profile = np.mean([np.mean(pk, axis=0) for pk in per_packing if pk], axis=0)
        jpk = int(np.argmax(mean_profile))
        groups = [[float(p[jpk]) for p in pk] for pk in per_packing]
        mean, sb2, sw2 = anova(groups)
        P = sum(1 for g in groups if g)
        K = sum(len(g) for g in groups) / P
        rows.append({"theta": theta, "P": P, "K": K, "t_peak": float(grid[points[jpk]]), "mean": mean,
                     "sb2": sb2, "sw2": sw2, "se": math.sqrt((max(sb2, 0) + sw2 / K) / P), "groups": groups})
    return rows, max(1, int(width // h)), worst


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folders", nargs="+")
    ap.add_argument("--w", type=float, default=6.0, help="coarse-graining width, <d> (dem-layer --w)")
    ap.add_argument("--spacing", type=float, default=0.5, help="profile grid step, <d>")
    ap.add_argument("--target", type=float, default=0.002, help="standard error wanted at the peak, sigma h / F0")
    ap.add_argument("--prep-seconds", type=float, default=36.5, help="CPU seconds of one preparation (GG, 3600 grains)")
    ap.add_argument("--response-seconds", type=float, default=0.21, help="CPU seconds of one MD response (3600 grains)")
    ap.add_argument("--theta-count", type=int, default=5, help="overload angles per position")
    ap.add_argument("--bootstrap", type=int, default=400, help="resamplings of the packings for the error of rho")
    ap.add_argument("--check", action="store_true", help="compare with the folder's profile CSVs")
    a = ap.parse_args()

    print("folder theta P K t_peak mean s_w s_b^2 rho se(P,K)")
    table, at_zero, worst_check, most_positions = [], [], 0.0, 1000
    for folder in a.folders:
        rows, positions, worst = analyse(folder, a.w, a.spacing, a.check)
        most_positions = min(most_positions, positions)
        worst_check = max(worst_check, worst or 0.0)
        for r in rows:
            table.append((folder, r["groups"]))
            if r["theta"] == 0:
                at_zero.append(r["sw2"])
            print(f"{os.path.basename(os.path.normpath(folder))} {r['theta']:+.0f} {r['P']} {r['K']:.2f} "
                  f"{r['t_peak']:+.3f} {r['mean']:.4f} {math.sqrt(r['sw2']):.4f} {r['sb2']:+.2e} "
                  f"{r['sb2'] / (r['sb2'] + r['sw2']):+.3f} {r['se']:.4f}")

    rng = random.Random(1)
    sizes = {folder: len(groups) for folder, groups in table}
    rho = pooled_rho(table, {f: range(n) for f, n in sizes.items()})
    boot = [pooled_rho(table, {f: [rng.randrange(n) for _ in range(n)] for f, n in sizes.items()})
            for _ in range(a.bootstrap)]
    bm = sum(boot) / len(boot)
    rho_err = math.sqrt(sum((x - bm) ** 2 for x in boot) / (len(boot) - 1))
    # The design uses theta = 0, the highest peak, at the angle where it scatters most.
    sw2 = max(at_zero or [anova(g)[2] for _, g in table])
    sb2 = max(0.0, rho) / (1 - max(0.0, rho)) * sw2
    print(f"\npooled intra-packing correlation rho = {rho:.3f} +- {rho_err:.3f} (sum of s_b^2 over sum of s_b^2 + s_w^2, "
          f"{len(table)} (folder, theta); error: {a.bootstrap} bootstrap resamplings of the packings)")
    print(f"largest scatter of one response at theta = 0: s_w = {math.sqrt(sw2):.4f} (sigma h / F0); "
          f"s_b = {math.sqrt(sb2):.4f} from the pooled rho")
    print(f"\nfor a standard error {a.target} at the peak, {a.theta_count} theta per position, "
          f"{a.prep_seconds} s per preparation, {a.response_seconds} s per response:")
    print("K P responses_per_theta se cpu_seconds_per_angle")
    best = None
    for K in range(1, most_positions + 1):
        P = math.ceil((sb2 + sw2 / K) / a.target**2)
        se = math.sqrt((sb2 + sw2 / K) / P)
        cost = P * (a.prep_seconds + K * a.theta_count * a.response_seconds)
        print(f"{K} {P} {P * K} {se:.4f} {cost:.0f}")
        if best is None or cost < best[2]:
            best = (K, P, cost)
    print(f"cheapest: {best[1]} packings x {best[0]} positions, {best[2]:.0f} CPU s per angle")
    if a.check:
        print(f"\ncheck against the profile CSVs: largest difference {worst_check:.2e} of the peak")
        if not worst_check < 1e-9:
            sys.exit(1)


if __name__ == "__main__":
    main()
