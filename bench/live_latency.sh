#!/usr/bin/env bash
# Benchmark of `navigator live` on gpsd: gpsfake replays the real Kubicka drive's NMEA on
# loopback (behind 600 epochs without a fix, while live connects); live matches it on the
# Kubicka map and reports the latency from the gpsd socket read to the TRACK row's flush
# (median and 99th percentile), and how much of match's route it shares.
# Usage: bench/live_latency.sh [BUILD_DIR] [RUNS]      (Release build; needs gpsd-clients)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
runs=${2:-3}
nav=$build/apps/navigator
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$nav" import --quiet --osm "$root/tests/data/kubicka/derived_00000000.osm.pbf" --out "$work/k.gpkg"
python3 - "$root/tests/data/kubicka/00000000.nmea" "$work/replay.nmea" <<'PY'
import sys
def s(b):
    c = 0
    for ch in b:
        c ^= ord(ch)
    return "$%s*%02X\r\n" % (b, c)
with open(sys.argv[2], "w", newline="") as o:
    for i in range(600):
        t = 86400 - 600 + i
        o.write(s("GNGGA,%02d%02d%02d.00,,,,,0,00,99.9,,M,,M,," % (t // 3600, t % 3600 // 60, t % 60)))
    o.write(open(sys.argv[1]).read())
PY
"$nav" match --map "$work/k.gpkg" --gps "$root/tests/data/kubicka/00000000.nmea" \
  --route-out "$work/match.csv" >/dev/null
python3 - "$work/match.csv" "$work/match_pairs.csv" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))[1:]
with open(sys.argv[2], "w") as o:
    o.write("from_node_id,to_node_id\n")
    for a, b in zip(rows, rows[1:]):
        if a[1] == b[1]:
            o.write("%s,%s\n" % (a[0], b[0]))
PY
for i in $(seq 1 "$runs"); do
  port=$((29500 + i))
  gpsfake -1 -q -t -W 2 -P $port -c 0.002 "$work/replay.nmea" >/dev/null 2>&1 &
  "$nav" live --gpsd 127.0.0.1:$port --map "$work/k.gpkg" --out "$work/t.csv" \
    --route-out "$work/live.csv" 2> "$work/summary.txt"
  wait || true
  grep -E "track rows|latency" "$work/summary.txt"
  "$nav" eval --map "$work/k.gpkg" --route "$work/live.csv" --gt-route "$work/match_pairs.csv" \
    | grep "route accuracy" | sed 's/^/share of match'"'"'s route: /'
done
