#!/usr/bin/env bash
# Regenerates the bundled sample drive (data/sample): a simulated 30-minute urban drive on the
# real Monaco extract (tests/data/osm/monaco.osm.pbf), seed 5, dated so the magnetic model's
# declination stays the same in any year. Deterministic: the same build writes the same bytes.
set -euo pipefail
cd "$(dirname "$0")/.."
nav=build/release/apps/navigator
[ -x "$nav" ] || bash scripts/build.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$nav" import --quiet --osm tests/data/osm/monaco.osm.pbf --out "$tmp/monaco.gpkg"
"$nav" simulate --quiet --map "$tmp/monaco.gpkg" --out "$tmp/drive.csv" --duration 1800 \
  --seed 5 --scenario urban --date 2026-12-13 --truth-route data/sample/monaco_truth_route.csv
gzip -9 -n -c "$tmp/drive.csv" > data/sample/monaco_drive.csv.gz
ls -l data/sample
