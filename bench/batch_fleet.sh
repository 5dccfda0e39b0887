#!/usr/bin/env bash
# Fleet figures (issue 16): DRIVES simulated 30-minute drives at 10 Hz on the Monaco extract run
# by `navigator batch` with 1 and 2 threads, and by `python3 -m navigator.fleet` on a local Dask
# cluster of 2 worker processes; wall time and drives per minute each.
# Usage: bench/batch_fleet.sh [BUILD_DIR] [DRIVES]      (Release build; python3-distributed)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
drives=${2:-20}
nav=$build/apps/navigator
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$nav" import --quiet --osm "$root/tests/data/osm/monaco.osm.pbf" --out "$work/m.gpkg" > /dev/null
mkdir -p "$work/drives"
for i in $(seq 1 "$drives"); do
  "$nav" simulate --quiet --map "$work/m.gpkg" --out "$work/drives/d$i.csv" --duration 1800 \
    --seed "$i" > /dev/null
done
timed() {  # LABEL COMMAND...
  local label=$1
  shift
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > /dev/null
  t1=$(date +%s.%N)
  printf '%-52s %6.2f s  %6.1f drives/min\n' "$label" "$(echo "$t1 - $t0" | bc)" \
    "$(echo "$drives * 60 / ($t1 - $t0)" | bc -l)"
}
echo "$drives drives of 30 min at 10 Hz on Monaco, with the map"
for jobs in 1 2; do
  timed "navigator batch --jobs $jobs" "$nav" batch --quiet --jobs "$jobs" --map "$work/m.gpkg" \
    --drives "$work/drives" --out "$work/out$jobs"
done
lib=$(find "$build" -name 'libnavigator.so' | head -1)
timed "python3 -m navigator.fleet (local, 2 workers)" env NAVIGATOR_LIBRARY="$lib" \
  PYTHONPATH="$root/python" /usr/bin/python3 -m navigator.fleet --quiet --scheduler local \
  --workers 2 --map "$work/m.gpkg" --drives "$work/drives" --out "$work/dask"
cmp "$work/out1/d1/track.csv" "$work/dask/d1/track.csv" && echo "fleet output = batch output"
