# cleave: thin wrapper over CMake. `make` builds build/cleave (Release); `make test` sets up, builds
# and runs the whole suite (Release, then again under AddressSanitizer + UBSan); `make demo` runs
# the flagship example.
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
PY := /usr/bin/python3

FUZZ_SECONDS ?= 60
.PHONY: all setup build test test-release test-sanitize test-study demo bench fuzz docs clean

all: build

setup:
	@bash tools/setup.sh

build/CMakeCache.txt:
	cmake -S . -B build -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: build/CMakeCache.txt
	cmake --build build -j $(JOBS)

test: setup
	$(MAKE) build
	$(MAKE) test-release
	$(MAKE) test-sanitize

test-release:
	cd build && ctest --output-on-failure -j $(JOBS) -LE study

# The comparison workflow's tests (issue 5) with all eight hidden-effect scenarios; long (about 20 minutes on
# 2 cores). `make test` runs their fast subset (ctest deck_test_study_fast).
test-study: build
	cd build && ctest --output-on-failure -L study

# The sanitizer build skips tests labelled `slow` (whole-specimen deck runs); every unit,
# physics and bad-deck test runs under ASan + UBSan, and any report fails the suite.
test-sanitize:
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCLEAVE_SANITIZE=ON -DCLEAVE_OPENMP=OFF $(CMAKE_FLAGS)
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -LE slow

demo: setup
	$(MAKE) build
	cd examples/ucs_flaw && ../../build/cleave -in in.ucs -var alpha 45 -var res quick
	$(PY) tools/cleave_plot.py stress-strain examples/ucs_flaw/log.cleave -o examples/ucs_flaw/demo_stress_strain.png

bench: setup
	cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DCLEAVE_BENCH=ON -DCLEAVE_TESTS=OFF
	cmake --build build-bench -j $(JOBS)
	@echo "kernels: build-bench/bench/cleave_bench ; whole runs: bench/run_all.sh"

fuzz: setup
	CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCLEAVE_FUZZ=ON -DCLEAVE_TESTS=OFF -DCLEAVE_OPENMP=OFF
	cmake --build build-fuzz -j $(JOBS)
	bash tests/fuzz/run.sh build-fuzz $(FUZZ_SECONDS)

clean:
	rm -rf build build-asan build-bench build-fuzz
