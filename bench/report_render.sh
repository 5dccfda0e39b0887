#!/usr/bin/env bash
# Benchmark of `navigator report`: a simulated 50-minute drive at 10 Hz on the Monaco extract,
# replayed with the map and a 10-minute GPS outage; prints the page's size, the time to write
# it, headless Chromium's wall time to load and render it (--dump-dom, then a screenshot), its
# wall time on an empty page (the browser's own start), and the page's load time inside the
# browser (parse, style, layout of every SVG: a wrapper page times the report's iframe to onload).
# Usage: bench/report_render.sh [BUILD_DIR] [RUNS]      (Release build; needs chromium)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
runs=${2:-3}
nav=$build/apps/navigator
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$nav" import --quiet --osm "$root/tests/data/osm/monaco.osm.pbf" --out "$work/m.gpkg" >/dev/null
"$nav" simulate --quiet --map "$work/m.gpkg" --out "$work/d.csv" --duration 3000 --seed 4 >/dev/null
"$nav" run --quiet --drive "$work/d.csv" --map "$work/m.gpkg" --gps-outage 1200:1800 \
  --out "$work/t.csv" --route-out "$work/r.csv" --json > "$work/run.json"
echo "track rows: $(($(wc -l < "$work/t.csv") - 1))"
start=$(date +%s.%N)
"$nav" report --drive "$work/d.csv" --track "$work/t.csv" --map "$work/m.gpkg" \
  --route "$work/r.csv" --summary "$work/run.json" --outage 1200:1800 --out "$work/r.html" 2>/dev/null
end=$(date +%s.%N)
printf 'report written in %.2f s, %s bytes\n' "$(echo "$end - $start" | bc)" "$(stat -c %s "$work/r.html")"
flags=(--headless --no-sandbox --disable-gpu --user-data-dir="$work/profile")
echo '<!DOCTYPE html><html><body>empty</body></html>' > "$work/empty.html"
cat > "$work/timer.html" <<'HTML'
<!DOCTYPE html><html><body><div id="t">not loaded</div><script>
var t0 = performance.now(), f = document.createElement('iframe');
f.width = 1100; f.height = 2000;
f.onload = function () {
  document.getElementById('t').textContent = 'in-page ' + (performance.now() - t0).toFixed(0) + ' ms';
};
f.src = 'r.html'; document.body.appendChild(f);
</script></body></html>
HTML
for i in $(seq 1 "$runs"); do
  start=$(date +%s.%N)
  chromium "${flags[@]}" --dump-dom "file://$work/empty.html" > /dev/null 2>&1
  base=$(date +%s.%N)
  printf 'chromium on an empty page (its own start): %.2f s; ' "$(echo "$base - $start" | bc)"
  start=$(date +%s.%N)
  chromium "${flags[@]}" --dump-dom "file://$work/r.html" > /dev/null 2>&1
  mid=$(date +%s.%N)
  chromium "${flags[@]}" --window-size=1100,2000 --screenshot="$work/s.png" "file://$work/r.html" \
    > /dev/null 2>&1
  end=$(date +%s.%N)
  inpage=$(chromium "${flags[@]}" --dump-dom "file://$work/timer.html" 2>/dev/null |
    grep -o 'in-page [0-9]* ms' || echo 'in-page ? ms')
  printf 'chromium: load and render (dump-dom) %.2f s, screenshot %.2f s, the page alone %s\n' \
    "$(echo "$mid - $start" | bc)" "$(echo "$end - $mid" | bc)" "${inpage#in-page }"
done
