#!/usr/bin/python3
"""Longer versions of the hidden-effect tests (tests/decks/test_study.py): larger specimens (25 x 50 mm,
0.5-0.75 mm disks, a 30 mm Brazilian disc), every scenario, and a summary table.

Usage: PYTHONPATH=tools /usr/bin/python3 bench/study/run_hidden.py /path/to/cleave [-o DIR] [-j N]
                                       [--size small|large] [--only NAME[,NAME]] [--no-calibrate]

Writes DIR/NAME/{measurements.yaml,study.yaml,diagnose/,calibrate/} and DIR/summary.md; results of a run
on this machine are kept in bench/study/RESULTS.md.
"""
import argparse
import os
import sys
import time

from cleave_study import hidden


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("cleave")
    ap.add_argument("-o", "--out", default="hidden_bench")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--size", default="large", choices=["small", "large"])
    ap.add_argument("--only", default=None)
    ap.add_argument("--no-calibrate", action="store_true")
    a = ap.parse_args()
    names = a.only.split(",") if a.only else list(hidden.SCENARIOS)
    os.makedirs(a.out, exist_ok=True)
    cache = os.path.join(a.out, "cache")
    lines = [f"# hidden-effect benchmark ({a.size} specimens, -j {a.jobs})", ""]
    t0 = time.time()
    for n in names:
        r = hidden.run_scenario(n, a.out, os.path.abspath(a.cleave), a.jobs, cache, a.size, not a.no_calibrate)
        s = hidden.summary(r)
        print(s, flush=True)
        lines.append("- " + s)
    lines.append("")
    lines.append(f"total {time.time() - t0:.0f} s")
    with open(os.path.join(a.out, "summary.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
