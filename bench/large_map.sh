#!/usr/bin/env bash
# Country-size figures (issue 16), not part of .ci/run: Monaco tiled COPIES times (default 56:
# 10.1 M OSM nodes) by tile_osm, imported, then `navigator match` of two fixes and `navigator
# run --map` of a simulated 1-hour drive on it, each with its wall time and peak RSS
# (/usr/bin/time). The drive is on the first copy (Monaco's own coordinates).
# Usage: bench/large_map.sh [BUILD_DIR] [COPIES]      (Release build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
copies=${2:-56}
nav=$build/apps/navigator
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
measure() {  # LABEL COMMAND...: wall time and peak RSS of the command
  local label=$1
  shift
  /usr/bin/time -f "%e %M" -o "$work/time" "$@" > "$work/out" 2>&1 || {
    cat "$work/out"
    exit 1
  }
  read -r wall kib < "$work/time"
  printf '%-58s %7.2f s  %8.1f MiB\n' "$label" "$wall" "$(echo "$kib / 1024" | bc -l)"
}
"$build/bench/tile_osm" "$root/tests/data/osm/monaco.osm.pbf" "$work/tiled.osm.pbf" "$copies"
measure "import $copies copies" "$nav" import --quiet --osm "$work/tiled.osm.pbf" --out "$work/tiled.gpkg"
"$nav" inspect "$work/tiled.gpkg" | head -4
printf 'map file: %s MiB\n' "$(($(stat -c %s "$work/tiled.gpkg") / 1048576))"
"$nav" import --quiet --osm "$root/tests/data/osm/monaco.osm.pbf" --out "$work/monaco.gpkg" > /dev/null
"$nav" simulate --quiet --map "$work/monaco.gpkg" --out "$work/d.csv" --duration 3600 --seed 3 > /dev/null
cat > "$work/two.gpx" <<'GPX'
<?xml version="1.0"?>
<gpx version="1.1" creator="bench" xmlns="http://www.topografix.com/GPX/1/1"><trk><trkseg>
<trkpt lat="43.7384" lon="7.4246"><time>2024-01-01T00:00:00Z</time></trkpt>
<trkpt lat="43.7386" lon="7.4250"><time>2024-01-01T00:00:05Z</time></trkpt>
</trkseg></trk></gpx>
GPX
for load in area whole; do
  measure "match of two fixes, --map-load $load" "$nav" match --quiet --map-load "$load" \
    --map "$work/tiled.gpkg" --gps "$work/two.gpx" --route-out "$work/r.csv"
done
for load in area whole; do
  measure "run --map of a 1-hour 10-Hz drive, --map-load $load" "$nav" run --quiet \
    --map-load "$load" --map "$work/tiled.gpkg" --drive "$work/d.csv" --out "$work/t.csv" \
    --route-out "$work/rr.csv"
done
