#!/usr/bin/python3
"""A/B timing of two cleave binaries that survives a drifting VM: both run at the same time.

    /usr/bin/python3 bench/paired.py --rounds 4 A_BINARY B_BINARY -- -in DECK [-var NAME VALUE ...]

Each round starts A and B together, one thread each, A pinned to core 0 and B to core 1, and the
next round swaps the cores. Whatever the host does to the machine in that minute, it does to both:
the ratio B/A within a round is what this script reports (median and range over the rounds), with the
loop time and LAMMPS-style sections of each run. The two runs share the L3 cache and memory
bandwidth, so the absolute times are those of a loaded machine, the same for both.

On a shared 2-core VM, whose speed drifted by up to 40 % within minutes, runs of one
binary after the other (even interleaved in rounds) could not resolve a 10 % change; paired rounds did.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys

LOOP = re.compile(r"Loop time of ([0-9.eE+-]+)")
SECTION = re.compile(r"^(Pair|Bond|Neigh|Modify)\s*\|\s*([0-9.eE+-]+)", re.M)
KEYS = ["Loop", "Pair", "Bond", "Modify"]


def parse(out):
    m = LOOP.search(out)
    if not m:
        return None
    t = {"Loop": float(m.group(1))}
    for name, v in SECTION.findall(out):
        t[name] = float(v)
    return t


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--cores", default="0,1", help="the two cores (taskset -c)")
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("deck", nargs=argparse.REMAINDER, help="-- then the cleave arguments (without -threads)")
    args = ap.parse_args()
    deck = args.deck[1:] if args.deck[:1] == ["--"] else args.deck
    if not deck:
        ap.error("give the deck arguments after --")
    cores = args.cores.split(",")
    if len(cores) != 2:
        ap.error("--cores needs two cores")
    env = dict(os.environ, OMP_NUM_THREADS="1", OMP_PROC_BIND="false")
    ratios = {k: [] for k in KEYS}
    print(f"A = {args.a}\nB = {args.b}\ndeck: {' '.join(deck)}")
    print("| round | A on | " + " | ".join(f"A {k}" for k in KEYS) + " | " + " | ".join(f"B {k}" for k in KEYS) +
          " | B/A loop |")
    print("|---" * (3 + 2 * len(KEYS)) + "|")
    for r in range(args.rounds):
        ca, cb = (cores[0], cores[1]) if r % 2 == 0 else (cores[1], cores[0])
        procs = [subprocess.Popen(["taskset", "-c", c, exe] + deck + ["-threads", "1", "-log", "none"],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
                 for exe, c in ((args.a, ca), (args.b, cb))]
        outs = [p.communicate()[0] for p in procs]
        ta, tb = parse(outs[0]), parse(outs[1])
        if any(p.returncode != 0 for p in procs) or ta is None or tb is None:
            for name, p, o in zip("AB", procs, outs):
                sys.stderr.write(f"--- {name} (exit {p.returncode}):\n{o[-2000:]}\n")
            sys.exit(1)
        for k in KEYS:
            if k in ta and k in tb and ta[k] > 0:
                ratios[k].append(tb[k] / ta[k])
        cells = [f"{ta.get(k, float('nan')):.3f}" for k in KEYS] + [f"{tb.get(k, float('nan')):.3f}" for k in KEYS]
        print(f"| {r + 1} | core {ca} | " + " | ".join(cells) + f" | {tb['Loop'] / ta['Loop']:.3f} |", flush=True)
    print("\nB/A within a round, median (min-max):")
    for k in KEYS:
        v = ratios[k]
        if v:
            print(f"  {k:6s} {statistics.median(v):.3f} ({min(v):.3f}-{max(v):.3f})")


if __name__ == "__main__":
    main()
