#!/usr/bin/env bash
# Soak test: a bonded specimen for a million steps; the resident memory is sampled every 10 s and
# must not grow after the start-up (the printed slope is in MB per hour).
#   bash bench/soak.sh [path/to/cleave] [steps]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cleave=${1:-$here/../build/cleave}
steps=${2:-1000000}
work=$(mktemp -d)
cd "$work"
cp "$here/../examples/ucs_flaw/in.ucs" .
# a slow platen keeps the specimen loading for the whole run; halt disabled by a huge peak threshold
"$cleave" -in in.ucs -var res quick -var platen_speed 0.002 -screen none -log log.txt &
pid=$!
echo "t_s rss_MB" > rss.txt
t=0
while kill -0 $pid 2>/dev/null; do
  rss=$(awk '/VmRSS/ {print $2/1024}' /proc/$pid/status 2>/dev/null || true)
  [ -n "$rss" ] && echo "$t $rss" >> rss.txt
  sleep 10; t=$((t + 10))
  grep -q "^ *$steps " log.txt 2>/dev/null && kill $pid 2>/dev/null || true
done
/usr/bin/python3 - <<'PY'
import numpy as np
d = np.loadtxt("rss.txt", skiprows=1, ndmin=2)
if len(d) < 4: print("too short to judge:", d.tolist()); raise SystemExit(0)
d = d[len(d) // 4:]  # after the start-up
slope = np.polyfit(d[:, 0] / 3600, d[:, 1], 1)[0]
print(f"rss {d[0,1]:.1f} -> {d[-1,1]:.1f} MB over {d[-1,0]-d[0,0]:.0f} s, slope {slope:.3f} MB/h")
PY
rm -rf "$work"
