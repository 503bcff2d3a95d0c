# cleave: thin wrapper over CMake. `make` builds build/cleave (Release) for this machine's vector units
# (-march=native), `make PORTABLE=1` the generic x86-64 binary (the same results bit for bit; ctest
# native_bits); `make test` sets up, builds and runs the whole suite (Release, then again under
# AddressSanitizer + UBSan, generic); `make demo` installs only what the flagship example needs, builds
# cleave alone and runs the example. `cmake --install build --prefix P` installs P/bin/cleave and
# P/share/cleave.
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_FLAGS ?=
PY := /usr/bin/python3
NATIVE := $(if $(filter 1 yes YES on ON true TRUE,$(PORTABLE)),OFF,ON)
# build/ is configured again when its cache differs from what is asked (flavour, tests on or off);
# `make demo` keeps the cached test setting and configures a new build/ without the tests.
CACHED_TESTS := $(shell sed -n 's/^CLEAVE_TESTS:BOOL=//p' build/CMakeCache.txt 2>/dev/null)
configure = @grep -qx 'CLEAVE_NATIVE:BOOL=$(NATIVE)' build/CMakeCache.txt 2>/dev/null && \
  grep -qx 'CLEAVE_TESTS:BOOL=$(1)' build/CMakeCache.txt || \
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCLEAVE_NATIVE=$(NATIVE) -DCLEAVE_TESTS=$(1) $(CMAKE_FLAGS)

FUZZ_SECONDS ?= 60
.PHONY: all setup setup-demo build test test-release test-sanitize test-study demo bench fuzz docs clean

all: build

# The Debian packages of the whole suite (tools/setup.sh test includes the demo's).
setup:
	@bash tools/setup.sh test

setup-demo:
	@bash tools/setup.sh demo

build:
	$(call configure,ON)
	cmake --build build -j $(JOBS)

test: setup
	$(MAKE) build
	$(MAKE) test-release
	$(MAKE) test-sanitize

# Each suite prints how many tests ran and how many were skipped (tests/ctest_summary.sh); a test that
# cannot run fails, so on a machine set up by tools/setup.sh the skip count is 0.
test-release:
	bash tests/ctest_summary.sh release build -LE study

# The comparison workflow's tests with all eight hidden-effect scenarios; long (about 20 minutes on
# 2 cores). `make test` runs their fast subset (ctest deck_test_study_fast).
test-study: build
	cd build && ctest --output-on-failure -L study

# The sanitizer suite: every unit, physics, bad-deck and fuzz-replay test, and the paths every user takes
# (tests/sanitize: each example deck and study template cut short, a restart continued, `cleave compare`
# on a tiny study, `cleave -h`), under ASan + UBSan with leak detection, threads on; any report fails it.
# Label `slow` keeps out only the whole-specimen deck runs, which the Release suite runs.
test-sanitize:
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCLEAVE_SANITIZE=ON -DCLEAVE_NATIVE=OFF $(CMAKE_FLAGS)
	cmake --build build-asan -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  bash tests/ctest_summary.sh sanitizer build-asan -LE slow

demo: setup-demo
	$(call configure,$(or $(CACHED_TESTS),OFF))
	cmake --build build -j $(JOBS) --target cleave
	cd examples/ucs_flaw && ../../build/cleave -in in.ucs -var alpha 45 -var res quick
	$(PY) tools/cleave_plot.py stress-strain examples/ucs_flaw/log.cleave -o examples/ucs_flaw/demo_stress_strain.png

bench: setup
	cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DCLEAVE_BENCH=ON -DCLEAVE_TESTS=OFF -DCLEAVE_NATIVE=$(NATIVE)
	cmake --build build-bench -j $(JOBS)
	@echo "kernels: build-bench/bench/cleave_bench ; whole runs: bench/run_all.sh"

fuzz: setup
	CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCLEAVE_FUZZ=ON -DCLEAVE_TESTS=OFF -DCLEAVE_OPENMP=OFF
	cmake --build build-fuzz -j $(JOBS)
	bash tests/fuzz/run.sh build-fuzz $(FUZZ_SECONDS)

clean:
	rm -rf build build-asan build-bench build-fuzz
