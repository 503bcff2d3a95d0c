#!/usr/bin/env bash
# Runs each libFuzzer harness of BUILD (configured with -DCLEAVE_FUZZ=ON, see tests/fuzz/CMakeLists.txt)
# for SECONDS over its committed seed corpus tests/fuzz/corpus/<harness>/, and fails if any finds a crash.
#
#   bash tests/fuzz/run.sh build-fuzz 60          # every harness, 60 s each (what `make fuzz` does)
#   bash tests/fuzz/run.sh build-fuzz 600 deck    # one harness
#
# The committed corpus is only read: new inputs go to BUILD/fuzz-work/corpus_<harness>/ (kept between
# runs, so a longer campaign continues where the last one stopped), crash reproducers to
# BUILD/fuzz-work/artifacts_<harness>/, the output to BUILD/fuzz-work/fuzz_<harness>.log.
# A reproducer replays with: BUILD/fuzz/fuzz_<harness> FILE. A finding that is fixed gets a test: a
# deck in tests/bad_decks/ (or a unit test) and the input in tests/fuzz/corpus/<harness>/.
set -uo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD [SECONDS] [HARNESS...]" >&2
  exit 2
fi
build=$(cd "$1" && pwd) || exit 2
secs=${2:-60}
shift $(( $# >= 2 ? 2 : 1 ))
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=(deck expression params)
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
work="$build/fuzz-work"
mkdir -p "$work"
# Leaks are findings too; UBSan stops at the first report (the build also has -fno-sanitize-recover).
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
status=0
for h in "${harnesses[@]}"; do
  bin="$build/fuzz/fuzz_$h"
  if [ ! -x "$bin" ]; then
    echo "run.sh: $bin is missing (configure with CXX=clang++ cmake -DCLEAVE_FUZZ=ON and build)" >&2
    exit 2
  fi
  if [ ! -d "$here/corpus/$h" ]; then
    echo "run.sh: no seed corpus $here/corpus/$h" >&2
    exit 2
  fi
  corpus="$work/corpus_$h"
  artifacts="$work/artifacts_$h"
  mkdir -p "$corpus" "$artifacts"
  dict=()
  [ -f "$here/dict/$h.dict" ] && dict=(-dict="$here/dict/$h.dict")
  log="$work/fuzz_$h.log"
  echo "== fuzz_$h: ${secs} s over $(ls "$here/corpus/$h" | wc -l) seeds (+ $(ls "$corpus" | wc -l) from earlier runs)"
  # Paths are absolute: the deck harness runs each input inside a scratch directory.
  "$bin" -max_total_time="$secs" -timeout=60 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "${dict[@]}" "$corpus" "$here/corpus/$h" >"$log" 2>&1
  rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  if [ $rc -ne 0 ]; then
    echo "FAIL fuzz_$h (exit $rc) after ${runs:-?} executions; reproducer(s) in $artifacts:"
    ls "$artifacts" | sed 's/^/    /'
    grep -E 'ERROR: |FUZZ FINDING|SUMMARY|runtime error' "$log" | head -20 | sed 's/^/    /'
    echo "    full output: $log"
    status=1
  else
    echo "   ok: ${runs:-?} executions, no crash (corpus now $(ls "$corpus" | wc -l) inputs)"
  fi
done
exit $status
