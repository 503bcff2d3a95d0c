#!/usr/bin/python3
"""The build for this machine (-march=native, the default) and the generic x86-64 build give the same bits.

Usage: /usr/bin/python3 tests/native/test_native_bits.py NATIVE_CLEAVE PORTABLE_BUILD_DIR [CMAKE_ARG ...]

Configures and builds the generic binary in PORTABLE_BUILD_DIR (-DCLEAVE_NATIVE=OFF -DCLEAVE_TESTS=OFF
and the CMAKE_ARGs, target cleave only; a second run rebuilds only what changed), then runs the decks of
tests/decks/test_threads.py -- the 2D bond kernel with bonds breaking (its vectorised path), 3D bonds,
Hertz contacts, walls, damping -- with both binaries on 1 and 2 threads and requires the thermo rows
(%.17g) and the final dumps to be identical byte for byte. Prints 'N passed, M failed', exits 1 on failure.
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))
import test_threads  # noqa: E402  (its DECKS and run(); PYTHONPATH=tests/decks, set by ctest)


def build_portable(build_dir, cmake_args):
    subprocess.run(["cmake", "-S", SOURCE, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release", "-DCLEAVE_NATIVE=OFF",
                    "-DCLEAVE_TESTS=OFF", *cmake_args], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", build_dir, "--target", "cleave", "-j", "2"], check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(build_dir, "CMakeCache.txt")) as fh:
        assert "CLEAVE_NATIVE:BOOL=OFF\n" in fh.read(), "the portable build is not configured with CLEAVE_NATIVE=OFF"
    return os.path.join(build_dir, "cleave")


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    native = os.path.abspath(sys.argv[1])
    portable = build_portable(os.path.abspath(sys.argv[2]), sys.argv[3:])
    passed = failed = 0
    for name, deck in test_threads.DECKS.items():
        with tempfile.TemporaryDirectory() as work:
            try:
                for t in (1, 2):
                    rows_n, dump_n = test_threads.run(native, deck, t, os.path.join(work, "native"))
                    rows_p, dump_p = test_threads.run(portable, deck, t, os.path.join(work, "portable"))
                    assert len(rows_n) > 3, f"no thermo rows: {rows_n}"
                    for a, b in zip(rows_n, rows_p):
                        assert a == b, f"{t} thread(s): thermo differs\n  native   {a}\n  portable {b}"
                    assert len(rows_n) == len(rows_p), f"{t} thread(s): {len(rows_n)} thermo rows native, {len(rows_p)} portable"
                    assert dump_n == dump_p, f"{t} thread(s): final dump differs"
                print(f"PASS {name}: {len(rows_n) - 1} thermo rows and the final dump identical, native and portable, "
                      "1 and 2 threads")
                passed += 1
            except Exception as e:  # noqa: BLE001
                print(f"FAIL {name}: {e}")
                failed += 1
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
