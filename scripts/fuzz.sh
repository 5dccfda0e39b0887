#!/usr/bin/env bash
# The libFuzzer harnesses (fuzz/): build them, make their seed corpora from tests/data, run them.
#
#   scripts/fuzz.sh build              configure and build build/fuzz (clang, -j2)
#   scripts/fuzz.sh seeds              seed corpora in build/fuzz/seeds/<target> (needs
#                                      build/release/apps/navigator for a track, a state, a map)
#   scripts/fuzz.sh run TARGET SECONDS every seed once, then SECONDS of fuzzing from them
#   scripts/fuzz.sh all SECONDS        run every target for SECONDS
#
# A finding (crash, sanitizer report, leak, timeout) exits non-zero; the input that caused it is
# kept in build/fuzz/findings/<target>/. Every finding becomes a test in tests/ once fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
FUZZ=build/fuzz
TARGETS=(drive_log drive_log_gzip nmea gpx trace track route_csv state config geopackage osm_xml
         osm_pbf capi gpsd_json)

build() {
  # -O1 and line tables only: the sanitizers' reports keep file and line, the build is faster.
  CC=clang CXX=clang++ cmake -S . -B "$FUZZ" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" -DNAV_BUILD_FUZZERS=ON >/dev/null
  cmake --build "$FUZZ" -j2
}

# seed TARGET FILE...: copies the files (each cut to 64 KiB: small inputs fuzz fast).
seed() {
  local t=$1
  shift
  mkdir -p "$FUZZ/seeds/$t"
  local f
  for f in "$@"; do
    head -c 65536 "$f" >"$FUZZ/seeds/$t/$(basename "$f")"
  done
}

seeds() {
  local nav=build/release/apps/navigator
  [ -x "$nav" ] || { echo "fuzz.sh: build the release tree first (scripts/build.sh)" >&2; exit 2; }
  rm -rf "$FUZZ/seeds" && mkdir -p "$FUZZ/seeds" "$FUZZ/work"
  local w=$FUZZ/work
  { zcat data/sample/monaco_drive.csv.gz || true; } | head -400 >"$w/sample_drive.csv"
  head -400 tests/data/rav4_i280.csv >"$w/rav4.csv"
  head -400 tests/data/berlin/berlin_potsdamer_platz.csv >"$w/berlin.csv"
  "$nav" run --quiet --drive "$w/sample_drive.csv" --out "$w/track.csv" --state "$w/car.state" \
    >/dev/null 2>&1
  "$nav" run --print-config >"$w/all.conf"
  osmium extract -O -b 7.419,43.734,7.421,43.736 tests/data/osm/monaco.osm.pbf \
    -o "$w/tiny.osm.pbf" >/dev/null 2>&1
  osmium cat -O "$w/tiny.osm.pbf" -o "$w/tiny.osm" >/dev/null 2>&1
  "$nav" import --quiet --osm "$w/tiny.osm.pbf" --out "$w/tiny.gpkg" >/dev/null
  head -c 20000 tests/data/kubicka/00000000.gpx >"$w/kubicka_head.gpx"
  # The Kubicka drive as u-blox NMEA (RMC, VTG, GGA), and a gpspipe -r capture of it.
  head -c 20000 tests/data/kubicka/00000000.nmea >"$w/kubicka_head.nmea"
  { echo '{"class":"VERSION","release":"3.22","proto_major":3,"proto_minor":14}'
    head -c 4000 tests/data/kubicka/00000000.nmea; } >"$w/gpspipe.nmea"
  # A few sentences as receivers write them, with their checksums.
  python3 - "$w/fixes.nmea" <<'PY'
import functools, sys
body = ["GPGGA,085800.00,4313.8440,N,00716.5233,E,1,08,1.0,10.0,M,48.0,M,,",
        "GPRMC,085800.00,A,4313.8440,N,00716.5233,E,10.5,45.0,180524,,,A",
        "GNGGA,085801.00,4313.8500,N,00716.5300,E,1,09,0.9,10.0,M,48.0,M,,",
        "GNRMC,085801.00,A,4313.8500,N,00716.5300,E,10.6,46.0,180524,,,A"]
with open(sys.argv[1], "w") as f:
    for b in body:
        f.write("$%s*%02X\r\n" % (b, functools.reduce(lambda a, c: a ^ ord(c), b, 0)))
PY
  seed drive_log "$w/sample_drive.csv" "$w/rav4.csv" "$w/berlin.csv"
  seed drive_log_gzip "$w/sample_drive.csv" "$w/berlin.csv"
  seed nmea "$w/fixes.nmea" "$w/kubicka_head.nmea" "$w/gpspipe.nmea"
  # Findings once fixed stay in the seeds: every run replays them under the sanitizers.
  seed gpx "$w/kubicka_head.gpx" tests/data/graphhopper/issue-13.gpx \
    tests/data/fuzz/gpx_nul_byte_leak.gpx
  seed trace "$w/kubicka_head.gpx" "$w/fixes.nmea" "$w/gpspipe.nmea" "$w/berlin.csv" \
    tests/data/fuzz/trace_nul_byte_leak.gpx
  seed track "$w/track.csv"
  seed route_csv data/sample/monaco_truth_route.csv tests/data/kubicka/gt_route_nodes.csv
  seed state "$w/car.state"
  seed config "$w/all.conf" data/config/mems-gyro.conf
  # gpsd's JSON as gpspipe -w shows it; the C ABI's call sequences from bytes of real files.
  cat >"$w/gpsd.json" <<'JSON'
{"class":"VERSION","release":"3.22","rev":"3.22","proto_major":3,"proto_minor":14}
{"class":"DEVICES","devices":[{"class":"DEVICE","path":"/dev/ttyACM0","driver":"u-blox"}]}
{"class":"WATCH","enable":true,"json":true}
{"class":"SKY","device":"/dev/ttyACM0","hdop":0.9,"satellites":[]}
{"class":"TPV","device":"/dev/ttyACM0","mode":3,"time":"2024-05-18T08:58:00.000Z","lat":43.2307,"lon":7.2754,"altHAE":58.0,"track":45.0,"speed":5.4}
{"class":"TPV","device":"/dev/ttyACM0","mode":2,"time":"2024-05-18T08:58:01.000Z","lat":43.2308,"lon":7.2755,"track":45.5,"speed":5.5}
{"class":"SKY","device":"/dev/ttyACM0","hdop":1e200}
{"class":"TPV","device":"/dev/ttyACM0","mode":1,"time":"9999-12-31T23:59:59.000Z"}
JSON
  seed gpsd_json "$w/gpsd.json"
  seed capi "$w/rav4.csv" "$w/fixes.nmea" "$w/car.state" \
    tests/data/fuzz/capi_state_mag_amp_over_range.bin
  mkdir -p "$FUZZ/seeds/geopackage" && cp "$w/tiny.gpkg" "$FUZZ/seeds/geopackage/"
  mkdir -p "$FUZZ/seeds/osm_xml" && cp "$w/tiny.osm" "$FUZZ/seeds/osm_xml/"
  mkdir -p "$FUZZ/seeds/osm_pbf" && cp "$w/tiny.osm.pbf" "$FUZZ/seeds/osm_pbf/"
}

run() {
  local t=$1 seconds=$2
  local exe=$FUZZ/fuzz/fuzz_$t
  [ -x "$exe" ] || { echo "fuzz.sh: $exe is not built (scripts/fuzz.sh build)" >&2; exit 2; }
  [ -d "$FUZZ/seeds/$t" ] || { echo "fuzz.sh: no seeds (scripts/fuzz.sh seeds)" >&2; exit 2; }
  local max_len=65536
  case $t in geopackage | osm_xml) max_len=262144 ;; esac  # whole files of a few pages
  local corpus=$FUZZ/corpus/$t findings=$FUZZ/findings/$t
  mkdir -p "$corpus" "$findings"
  cp -n "$FUZZ/seeds/$t"/* "$corpus/" 2>/dev/null || true
  # Every seed once (they must all pass), then fuzz from the corpus.
  "$exe" -runs=0 -rss_limit_mb=2048 "$FUZZ/seeds/$t" 2>&1 | tail -n 2
  "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$max_len" \
    -artifact_prefix="$findings/" -print_final_stats=1 "$corpus" 2>&1 |
    grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|==|SUMMARY|Done)" || true
  # libFuzzer exits non-zero on a finding; so does the pipeline's first command under pipefail.
  [ -z "$(ls -A "$findings")" ] || { echo "fuzz.sh: $t: finding in $findings" >&2; exit 1; }
}

case "${1:-}" in
  build) build ;;
  seeds) seeds ;;
  run) run "$2" "$3" ;;
  all)
    for t in "${TARGETS[@]}"; do
      echo "== fuzz_$t"
      run "$t" "$2"
    done
    ;;
  *)
    sed -n '2,12p' "$0"
    exit 2
    ;;
esac
