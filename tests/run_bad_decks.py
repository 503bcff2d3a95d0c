#!/usr/bin/python3
"""Runs every malformed deck in tests/bad_decks and checks the error it must produce.

Each deck starts with one or more lines `# expect: TEXT`; the run must exit with status 1 within the
time bound, print `ERROR: <deck>:<line>: ` on stderr, contain every TEXT, and show no sanitizer report.
A deck may also hold `# args: ...` (extra command-line arguments) and `# timeout: SECONDS`.
Decks whose name ends in .bin are binary garbage and expect only `# expect` from a sidecar .expect file.
"""
import os
import re
import subprocess
import sys
import tempfile


def expectations(path):
    exp, args, timeout = [], [], 30
    side = path + ".expect"
    src = side if os.path.exists(side) else path
    with open(src, "rb") as f:
        for raw in f.read().split(b"\n")[:10]:
            line = raw.decode("utf-8", "replace")
            if line.startswith("# expect:"):
                exp.append(line[len("# expect:"):].strip())
            elif line.startswith("# args:"):
                args = line[len("# args:"):].split()
            elif line.startswith("# timeout:"):
                timeout = float(line.split(":", 1)[1])
    return exp, args, timeout


def main():
    cleave, deck_dir = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    decks = sorted(f for f in os.listdir(deck_dir) if f.endswith((".in", ".bin")))
    passed, failed = 0, []
    for name in decks:
        path = os.path.join(deck_dir, name)
        exp, extra, timeout = expectations(path)
        if not exp:
            failed.append((name, "deck has no '# expect:' line"))
            continue
        with tempfile.TemporaryDirectory() as tmp:
            # Run from the deck directory so relative includes resolve; outputs go to tmp.
            cmd = [cleave, "-in", name, "-log", os.path.join(tmp, "log.cleave")] + extra
            try:
                r = subprocess.run(cmd, cwd=deck_dir, capture_output=True, timeout=timeout,
                                   env=dict(os.environ, CLEAVE_OUTPUT_DIR=tmp))
            except subprocess.TimeoutExpired:
                failed.append((name, f"did not finish within {timeout} s"))
                continue
        err = r.stderr.decode("utf-8", "replace")
        problems = []
        if r.returncode != 1:
            problems.append(f"exit status {r.returncode}, expected 1")
        if not re.search(r"^ERROR: " + re.escape(name) + r":\d+: ", err, re.M) and not name.endswith(".bin"):
            problems.append("no 'ERROR: <file>:<line>: ' line")
        for e in exp:
            if e not in err:
                problems.append(f"missing expected text: {e!r}")
        if "Sanitizer" in err or "runtime error:" in err:
            problems.append("sanitizer report")
        if problems:
            failed.append((name, "; ".join(problems) + "\n    stderr: " + err.strip().replace("\n", "\n            ")))
        else:
            passed += 1
    for name, why in failed:
        print(f"FAIL {name}: {why}")
    print(f"{passed} passed, {len(failed)} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
