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
