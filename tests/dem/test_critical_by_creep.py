#!/usr/bin/env python3
"""dem/scripts/critical_by_creep.py on hand-made status files: the counts of
both verdicts and both alpha_c (the linear crossing of 1/2, computed here by
hand), a scan run with --free-creep-distance, and a refusal of status files
without free_displacement.  usage: test_critical_by_creep.py SCRIPT"""
import os
import subprocess
import sys
import tempfile


def status(folder, alpha, r, state, displacement=None, time_run=50, creep=None, verdict=None):
    lines = ["# kind: dem-critical-status", "# flow_rule: free-dynamics", "# free_time: 100", "# status: " + state,
             "# free_time_run: %g" % time_run]
    if displacement is not None:
        lines.append("# free_displacement: %g" % displacement)
    if creep is not None:
        lines.append("# free_creep_distance: %g" % creep)
    if verdict is not None:
        lines.append("# free_verdict: " + verdict)
    with open(os.path.join(folder, "alpha+%09.6f_r%05d.txt" % (alpha, r)), "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    script = sys.argv[1]
    with tempfile.TemporaryDirectory() as d:
        work = os.path.join(d, "scan.csv.work")
        os.mkdir(work)
        status(work, 10, 0, "static", 0.01)
        status(work, 10, 1, "static", 0.02)
        status(work, 10, 2, "static", 0.03, time_run=101, creep=1)  # still: static only by the creep verdict
        status(work, 10, 3, "static", 0.02, time_run=101, creep=1, verdict="rest")  # at rest in the last window
        status(work, 10, 4, "static", 0.02, time_run=60, creep=1, verdict="still")
        status(work, 11, 0, "flowing", 0.3, time_run=101)  # still
        status(work, 11, 1, "flowing", 5, time_run=101)
        status(work, 11, 2, "flowing", -7, time_run=101)
        for r in range(3):
            status(work, 12, r, "flowing", 50, time_run=101)
        out = subprocess.run([sys.executable, script, work, "--out", os.path.join(d, "t.csv")], capture_output=True,
                             text=True, check=True).stdout
        rows = [l for l in out.splitlines() if l and not l.startswith("#")]
        assert rows[1:] == ["10,5,3,2,0,0.6,1", "11,3,0,1,2,0,0.3333333333", "12,3,0,0,3,0,0"], out
        # Rest verdict: 3/5 at 10, 0 at 11 -> 10 + (0.6 - 0.5) / 0.6 = 10.1666...; creep: 1, 1/3 -> 10.75.
        assert "# alpha_c_rest_deg: 10.16666667\n" in out and "# alpha_c_creep_deg: 10.75\n" in out, out
        assert open(os.path.join(d, "t.csv")).read() == out
        status(work, 12, 3, "flowing", None, time_run=101)
        bad = subprocess.run([sys.executable, script, work], capture_output=True, text=True)
        assert bad.returncode != 0 and "free_displacement" in bad.stderr, bad.stderr
    print("critical_by_creep.py: both verdicts as computed by hand")


if __name__ == "__main__":
    main()
