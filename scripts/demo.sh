#!/usr/bin/env bash
# One command for the main job on data bundled in the repo: installs the packages, builds, and
# replays the real RAV4 drive (tests/data/rav4_i280.csv) through the engine.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
nav=build/release/apps/navigator
mkdir -p out
"$nav" inspect tests/data/rav4_i280.csv
echo
# The real RAV4 drive with GPS withheld from 20 s to 50 s: heading from gyro + GPS course (the
# compass is kept out), dead reckoning through the outage, scores against the fused truth.
"$nav" run --drive tests/data/rav4_i280.csv --out out/rav4_track.csv --date 2018-08-02 \
  --gps-outage 20:50 --score-after 2 --geojson out/rav4_track.json
echo
echo "track: out/rav4_track.csv, GeoJSON: out/rav4_track.json"

# The road map: a real OSM extract of Monaco (tests/data/osm), a simulated 30-minute drive on it
# (seed 5, GPS withheld 600-1200 s), replayed through the engine with the map, and the matched
# route scored against the simulator's truth. Figures from this drive are simulated.
echo
"$nav" import --quiet --osm tests/data/osm/monaco.osm.pbf --out out/monaco.gpkg
"$nav" simulate --quiet --map out/monaco.gpkg --out out/monaco_drive.csv --duration 1800 --seed 5 \
  --truth-route out/monaco_truth_route.csv
"$nav" run --quiet --map out/monaco.gpkg --drive out/monaco_drive.csv --out out/monaco_track.csv \
  --gps-outage 600:1200 --route-out out/monaco_route.csv
"$nav" eval --route out/monaco_route.csv --gt-route out/monaco_truth_route.csv --map out/monaco.gpkg
