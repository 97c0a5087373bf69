#!/usr/bin/env python3
"""fit/scripts/plot_scan.py: the error bar of a point is the jackknife error
of the --errors table at its (preparation, alpha), else the fit's stated
error (a point the jackknife left out, an alpha missing from the table, or
another preparation); without --errors every error is the stated one; the
PNG is written, and no temporary is left beside it.
usage: test_plot_scan.py SCRIPT"""
import importlib.util
import os
import sys
import tempfile

COLUMNS = ("G_over_E1", "E2_over_E1", "nu21", "tau_deg")


def check(condition, what):
    if not condition:
        sys.exit("FAILED: " + what)


def write(path, header, rows):
    with open(path, "w", encoding="utf-8") as f:
        f.write("# kind: test\n" + header + "\n" + "".join(r + "\n" for r in rows))


def main():
    spec = importlib.util.spec_from_file_location("plot_scan", sys.argv[1])
    plot_scan = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(plot_scan)
    with tempfile.TemporaryDirectory() as d:
        scan, errors = os.path.join(d, "scan.csv"), os.path.join(d, "jackknife.csv")
        # Stated errors 0.01, 0.02, 0.03, 1 at every alpha; GG at 0, 5, 10 and RL at 0.
        write(scan, "alpha_deg,preparation," + ",".join(f"{c},{c}_err" for c in COLUMNS),
              [f"{a},{p},0.4,0.01,0.8,0.02,0.2,0.03,5,1" for p, a in (("GG", 10), ("GG", 0), ("GG", 5), ("RL", 0))])
        # Jackknife errors 0.05, 0.06, 0.07, 4 for GG at 0, 10 deg at 10 (not in the scan), and none at 5.
        write(errors, "preparation,alpha_deg,sets," + ",".join(f"{c},{c}_err,{c}_jackknife_err" for c in COLUMNS),
              ["GG,0,12,0.4,0.01,0.05,0.8,0.02,0.06,0.2,0.03,0.07,5,1,4",
               "GG,10,12,0.4,0.01,10,0.8,0.02,10,0.2,0.03,10,5,1,10",
               "GG,7,12,0.4,0.01,9,0.8,0.02,9,0.2,0.03,9,5,1,9"])
        s = plot_scan.series(scan, errors)
        check(sorted(s) == ["GG", "RL"] and s["GG"]["alpha"] == [0, 5, 10], "series by preparation, sorted: " + str(s))
        check(s["GG"]["G_over_E1_err"] == [0.05, 0.01, 10] and s["GG"]["tau_deg_err"] == [4, 1, 10],
              "jackknife errors where the table has them, stated ones elsewhere: " + str(s["GG"]))
        check(s["GG"]["nu21_jackknife"] == [True, False, True], "the points with a jackknife error flagged")
        check(s["RL"]["E2_over_E1_err"] == [0.02] and s["RL"]["E2_over_E1_jackknife"] == [False],
              "another preparation keeps its stated errors")
        plain = plot_scan.series(scan)
        check(plain["GG"]["G_over_E1_err"] == [0.01] * 3 and not any(plain["GG"]["tau_deg_jackknife"]),
              "without --errors, the stated errors")
        out = os.path.join(d, "scan.png")
        check(plot_scan.main(["plot_scan.py", out, "--label", "a study", "--errors", errors, scan, scan]) == 0,
              "plot_scan.py exits 0")
        check(os.path.getsize(out) > 0 and not [f for f in os.listdir(d) if "tmp" in f],
              "the PNG written, no temporary left")
    print("plot_scan.py: errors from the jackknife table where it has them, else the stated ones")


if __name__ == "__main__":
    main()
