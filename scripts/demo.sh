#!/usr/bin/env bash
# One command for the main job on data bundled in the repo: installs the packages, builds,
# replays the real RAV4 drive (tests/data/rav4_i280.csv), the real Berlin city drive
# (tests/data/berlin) and the bundled simulated drive on the Monaco map (data/sample) through
# the engine, and prints the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
# Only what the demo runs: the packages to build the navigator program, and that program
# (scripts/test.sh installs and builds the rest).
bash scripts/setup.sh --demo
bash scripts/build.sh demo
nav=build/demo/apps/navigator
mkdir -p out
"$nav" inspect tests/data/rav4_i280.csv
echo
# The real RAV4 drive with GPS withheld from 20 s to 50 s: heading from gyro + GPS course (the
# compass is kept out), dead reckoning through the outage, scores against the fused truth.
"$nav" run --drive tests/data/rav4_i280.csv --out out/rav4_track.csv --date 2018-08-02 \
  --gps-outage 20:50 --score-after 2 --geojson out/rav4_track.json
echo
echo "track: out/rav4_track.csv, GeoJSON: out/rav4_track.json"

# The real Berlin drive around Potsdamer Platz: yaw rate and speed, city GPS 28 m off (median),
# no compass and no GPS course. The heading starts from the GPS motion; the forward filter, then
# the smoothed replay, against the reference trajectory (heading scored above 2 m/s).
echo
berlin=tests/data/berlin/berlin_potsdamer_platz.csv
"$nav" run --drive "$berlin" --out out/berlin_track.csv --min-speed-mps 2 --score-after 60 \
  --geojson out/berlin_track.json --quiet
echo
"$nav" run --drive "$berlin" --out out/berlin_smoothed.csv --min-speed-mps 2 --score-after 30 \
  --smooth --quiet
echo "tracks: out/berlin_track.csv (forward), out/berlin_smoothed.csv (smoothed)"

# The road map: the real OSM extract of Monaco (tests/data/osm) and the bundled simulated
# 30-minute drive on it (data/sample, made by scripts/make_sample.sh), with GPS withheld for ten
# minutes (600-1200 s). Replayed with the map, with all map feedback off, and without the map;
# the matched route is scored against the simulator's truth. Figures from it are simulated.
echo
"$nav" import --quiet --osm tests/data/osm/monaco.osm.pbf --out out/monaco.gpkg
drive=data/sample/monaco_drive.csv.gz
common=(--drive "$drive" --date 2026-12-13 --gps-outage 600:1200 --quiet)
"$nav" run "${common[@]}" --map out/monaco.gpkg --out out/monaco_track.csv \
  --route-out out/monaco_route.csv --geojson out/monaco_track.json --report out/report.html \
  | tee out/with_map.txt
"$nav" eval --route out/monaco_route.csv --gt-route data/sample/monaco_truth_route.csv \
  --map out/monaco.gpkg | tee out/route_score.txt
"$nav" run "${common[@]}" --map out/monaco.gpkg --out out/monaco_track_nofb.csv \
  --no-road-feedback > out/no_feedback.txt
"$nav" run "${common[@]}" --out out/monaco_track_nomap.csv > out/no_map.txt

figure() { grep -oE "$2" "$1" | head -1; }
echo
echo "== simulated Monaco drive, 30 min, GPS withheld 600-1200 s (data/sample) =="
for f in with_map no_feedback no_map; do
  printf '%-12s heading %-22s outage: %s, %s\n' "$f" \
    "$(figure out/$f.txt 'RMS [0-9.]+, median' | sed 's/, median//') deg" \
    "$(figure out/$f.txt 'worst [0-9.]+ m')" \
    "$(figure out/$f.txt 'end error [0-9.]+ m \([0-9.]+ % of distance\)')"
done
echo "matched $(figure out/route_score.txt 'route accuracy: [0-9.]+') (with the map)"
echo "GeoJSON: out/monaco_track.json (track), out/monaco_track.fixes.json, out/monaco_track.route.json"
echo "report (one offline HTML page: map, errors, compass, calibration, scores): out/report.html"

# The same map with a car that has no compass and a MEMS gyro whose bias wanders: here the road's
# heading is what holds the heading, and the position with it, through the outage (simulated).
"$nav" simulate --quiet --map out/monaco.gpkg --out out/gyro_only.csv --duration 1800 --seed 5 \
  --scenario gyro-only --date 2026-12-13 > /dev/null
gyro=(--drive out/gyro_only.csv --date 2026-12-13 --gps-outage 600:1200 --quiet)
"$nav" run "${gyro[@]}" --map out/monaco.gpkg --out out/gyro_only_track.csv > out/g_with_map.txt
"$nav" run "${gyro[@]}" --map out/monaco.gpkg --out out/gyro_only_track_nofb.csv \
  --no-road-feedback > out/g_no_feedback.txt
echo
echo "== simulated gyro-only car (no compass), same map, 30 min, GPS withheld 600-1200 s =="
for f in g_with_map g_no_feedback; do
  printf '%-14s heading %-22s outage: %s, %s\n' "${f#g_}" \
    "$(figure out/$f.txt 'RMS [0-9.]+, median' | sed 's/, median//') deg" \
    "$(figure out/$f.txt 'worst [0-9.]+ m')" \
    "$(figure out/$f.txt 'end error [0-9.]+ m \([0-9.]+ % of distance\)')"
done
