#!/usr/bin/env bash
# Runs ctest in a build tree and prints one closing line: how many tests ran, failed and were skipped.
#   bash tests/ctest_summary.sh NAME BUILD_DIR [CTEST_ARGS...]
# A skipped test is one that ctest reports as not run (a GoogleTest GTEST_SKIP, or a Python test whose
# output matches its SKIP_REGULAR_EXPRESSION); the suite prints their names. Exit status: ctest's.
set -uo pipefail
name=$1 dir=$2
shift 2
log="$dir/ctest-$name.log"
(cd "$dir" && ctest --output-on-failure -j "${JOBS:-$(nproc)}" "$@") 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
total=$(grep -Eo 'tests? failed out of [0-9]+' "$log" | grep -Eo '[0-9]+$' | tail -1)
failed=$(grep -Eo '[0-9]+ tests? failed out of' "$log" | grep -Eo '^[0-9]+' | tail -1)
skipped=$(grep -cE '^\s*[0-9]+ - .*\(Skipped\)' "$log")
if [ "$skipped" -gt 0 ]; then
  echo "skipped in the $name suite:"
  grep -E '^\s*[0-9]+ - .*\(Skipped\)' "$log"
fi
echo "$name: $(( ${total:-0} - ${failed:-0} - skipped )) passed, ${failed:-0} failed, $skipped skipped"
exit $rc
