#!/usr/bin/env bash
# Whole-run throughput: the 20,000-disk packing granular and bonded (1 and 2 threads), and the
# full-resolution flawed specimen. Prints particle-steps/s and peak resident memory.
#   bash bench/run_all.sh [path/to/cleave]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cleave=${1:-$here/../build/cleave}
work=$(mktemp -d)
cd "$work"
run() {  # label, args...
  local label=$1; shift
  /usr/bin/time -f "%M" -o mem.txt "$cleave" -log none -screen none "$@" > /dev/null
  /usr/bin/time -f "%M" -o mem.txt "$cleave" -log log.txt "$@" > out.txt
  local perf; perf=$(grep -m1 "particle-steps/s" log.txt | sed 's/.*, \([0-9.e+]*\) particle-steps.*/\1/')
  printf '%-40s %12s particle-steps/s   peak RSS %6.1f MB\n' "$label" "$perf" "$(echo "$(cat mem.txt)/1024" | bc -l)"
}
echo "machine: $(nproc) cores, $(lscpu | sed -n 's/Model name: *//p'), load $(cut -d' ' -f1-3 /proc/loadavg)"
run "granular 20k, 1 thread"  -in "$here/decks/in.bonded20k" -var mode granular -var steps 2000 -threads 1
run "bonded 20k, 1 thread"    -in "$here/decks/in.bonded20k" -var mode bonded -var steps 2000 -threads 1
run "bonded 20k, 2 threads"   -in "$here/decks/in.bonded20k" -var mode bonded -var steps 2000 -threads 2
rm -rf "$work"
