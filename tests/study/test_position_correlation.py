#!/usr/bin/env python3
"""fit/study/scripts/position_correlation.py against things true without it.

- anova: the one-way random-effects moment estimates of a hand-worked case,
  groups (1, 3) and (5, 7): grand mean 4, MS_within = 4 / 2 = 2,
  MS_between = 2 (2^2 + 2^2) / 1 = 16, n0 = 2, s_b^2 = (16 - 2) / 2 = 7; and,
  on 400 seeded groups of 6 drawn with s_b^2 = 1, s_w^2 = 4, estimates within
  four of their standard errors (sqrt(2 / (N - P)) s_w^2 for s_w^2,
  sqrt(2 / (P - 1)) (s_b^2 + s_w^2 / K) for s_b^2).
- On a tiny dem-layer ensemble (4 packings x 3 positions, every response
  kept): its coarse-graining reproduces the profile CSVs written by the C++
  profile builder (--check, 1e-9 of the peak); the peak and its value are the
  CSV's; and, the design being balanced, the random-effects standard error
  sqrt((s_b^2 + s_w^2 / K) / P) equals the CSV's standard error over packings
  sqrt(MS_between / (K P)) (an identity: s_b^2 = (MS_b - MS_w) / K,
  s_w^2 = MS_w) wherever s_b^2 >= 0, and exceeds it where s_b^2 < 0 is clipped.
- A folder without records is refused in one line, with a non-zero exit.
usage: test_position_correlation.py SCRIPT DEM_LAYER"""
import importlib.util
import math
import os
import random
import subprocess
import sys
import tempfile


def check(condition, what):
    if not condition:
        sys.exit("FAILED: " + what)


def read_profile(path):
    rows = [l.split(",") for l in open(path) if l and l[0] not in "#t"]
    return [(float(r[0]), float(r[1]), float(r[2])) for r in rows]


def main():
    script, dem_layer = sys.argv[1:3]
    spec = importlib.util.spec_from_file_location("position_correlation", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)

    mean, sb2, sw2 = module.anova([[1.0, 3.0], [5.0, 7.0]])
    check((mean, sb2, sw2) == (4.0, 7.0, 2.0), f"anova of (1, 3), (5, 7): {(mean, sb2, sw2)}, not (4, 7, 2)")
    rng = random.Random(2026)
    P, K = 400, 6
    groups = []
    for _ in range(P):
        b = rng.gauss(0.0, 1.0)
        groups.append([3.0 + b + rng.gauss(0.0, 2.0) for _ in range(K)])
    _, sb2, sw2 = module.anova(groups)
    check(abs(sw2 - 4.0) < 4 * 4.0 * math.sqrt(2 / (P * K - P)), f"s_w^2 = {sw2}, drawn with 4")
    check(abs(sb2 - 1.0) < 4 * (1.0 + 4.0 / K) * math.sqrt(2 / (P - 1)), f"s_b^2 = {sb2}, drawn with 1")

    with tempfile.TemporaryDirectory() as d:
        ensemble = os.path.join(d, "RL_alpha5")
        subprocess.run([dem_layer, "ensemble", "--protocol", "RL", "--grains", "200", "--alpha", "5", "--theta",
                        "0,30", "--positions", "3", "--realizations", "4", "--seed", "9", "--method", "linear",
                        "--quiet", "--out", ensemble], check=True, stdout=subprocess.DEVNULL)
        rows, positions, worst = module.analyse(ensemble, 6.0, 0.5, True)
        check(worst < 1e-9, f"the profile CSVs reproduced to {worst:.1e} of the peak")
        check(positions >= 3, f"three positions fit the layer ({positions})")
        check([r["theta"] for r in rows] == [0.0, 30.0], "one row per theta")
        clipped = 0
        for r in rows:
            check(r["P"] == 4 and r["K"] == 3.0, f"theta {r['theta']}: 4 packings x 3 positions, all kept")
            profile = read_profile(os.path.join(ensemble, "profile_theta%+04d.csv" % round(r["theta"])))
            t, value, err = max(profile, key=lambda row: row[1])
            check(abs(r["t_peak"] - t) < 1e-12 and abs(r["mean"] - value) < 1e-9 * value,
                  f"theta {r['theta']}: peak {r['mean']} at {r['t_peak']}, the CSV's {value} at {t}")
            if r["sb2"] >= 0:
                check(abs(r["se"] - err) < 1e-9 * err, f"theta {r['theta']}: se {r['se']} against the CSV's {err}")
            else:
                clipped += 1
                check(r["se"] > err, f"theta {r['theta']}: clipped se {r['se']} above the CSV's {err}")
        check(clipped < len(rows), "the identity checked at one theta at least")

        empty = os.path.join(d, "empty")
        os.mkdir(empty)
        refused = subprocess.run([sys.executable, script, empty], capture_output=True, text=True)
        message = refused.stderr.strip()
        check(refused.returncode != 0 and "no realization records" in message and "\n" not in message,
              "a folder without records refused in one line: " + message)
    print("position_correlation.py: anova, the profile CSVs, the standard-error identity and the refusal hold")


if __name__ == "__main__":
    main()
