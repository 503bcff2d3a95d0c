#!/usr/bin/env bash
# Soak test: a bonded specimen (bench/decks/in.soak: about 480 disks, every output active) for a
# million steps; the resident memory is sampled every 2 s and must not grow after the start-up (the
# printed slope is in MB per hour). The samples are kept in bench/soak_rss.txt.
#   bash bench/soak.sh [path/to/cleave] [steps]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cleave=${1:-$here/../build/cleave}
steps=${2:-1000000}
work=$(mktemp -d)
cd "$work"
"$cleave" -in "$here/decks/in.soak" -var steps "$steps" -screen none -log log.txt &
pid=$!
echo "t_s rss_MB" > rss.txt
t=0
while kill -0 $pid 2>/dev/null; do
  rss=$(awk '/VmRSS/ {print $2/1024}' /proc/$pid/status 2>/dev/null || true)
  [ -n "$rss" ] && echo "$t $rss" >> rss.txt
  sleep 2; t=$((t + 2))
done
wait $pid || { echo "cleave failed"; tail -5 log.txt; exit 1; }
grep -E "^ +[0-9]+ " log.txt | sed -n '2p;$p'
cp rss.txt "$here/soak_rss.txt"
/usr/bin/python3 - <<'PY'
import numpy as np
d = np.loadtxt("rss.txt", skiprows=1, ndmin=2)
if len(d) < 4: print("too short to judge:", d.tolist()); raise SystemExit(0)
d = d[len(d) // 4:]  # after the start-up
slope = np.polyfit(d[:, 0] / 3600, d[:, 1], 1)[0]
print(f"rss {d[0,1]:.1f} -> {d[-1,1]:.1f} MB over {d[-1,0]-d[0,0]:.0f} s, slope {slope:.3f} MB/h")
PY
rm -rf "$work"
