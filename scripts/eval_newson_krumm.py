#!/usr/bin/env python3
"""Score `navigator match` on the Newson & Krumm (2009) Seattle drive inside the Bellevue map.

Usage: eval_newson_krumm.py GPS_DATA_TXT [NAVIGATOR] [BELLEVUE_OSM]

Then, for sparse fixes: the 1-Hz match is taken as the reference route and `navigator eval
--every 10,30,60,120` matches every N-th fix from every offset against it (a consistency check:
the reference is the matcher's own, not the authors' ground truth).

The GPS file is Microsoft Research's, for research use only: it is not in this repository; pass
its path. Fixes with 0-based index 1068-2477 (file lines 1070-2479) lie inside the Bellevue OSM
extract (tests/data/graphhopper/bellevue.osm.gz). The authors' route ids refer to their own
network, so the scores are continuity (one piece, no break) and the distance from each fix to
its matched road (median, 95th percentile).
"""
import csv
import datetime
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    gps = sys.argv[1]
    nav = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "build/release/apps/navigator")
    osm = sys.argv[3] if len(sys.argv) > 3 else os.path.join(ROOT, "tests/data/graphhopper/bellevue.osm.gz")
    with open(gps) as f:
        lines = f.read().splitlines()[1:]
    fixes = lines[1068:2478]
    with tempfile.TemporaryDirectory() as tmp:
        gpx = os.path.join(tmp, "nk.gpx")
        with open(gpx, "w") as out:
            out.write('<?xml version="1.0" encoding="UTF-8"?>\n<gpx version="1.1" creator="eval" '
                      'xmlns="http://www.topografix.com/GPX/1/1"><trk><trkseg>\n')
            for line in fixes:
                d, t, lat, lon = line.split("\t")[:4]
                when = datetime.datetime.strptime(d + " " + t, "%d-%b-%Y %H:%M:%S")
                out.write(f'<trkpt lat="{lat}" lon="{lon}"><time>{when.isoformat()}Z</time></trkpt>\n')
            out.write("</trkseg></trk></gpx>\n")
        gpkg = os.path.join(tmp, "bellevue.gpkg")
        subprocess.run([nav, "import", "--quiet", "--osm", osm, "--out", gpkg], check=True,
                       stdout=subprocess.DEVNULL)
        route, points = os.path.join(tmp, "route.csv"), os.path.join(tmp, "points.csv")
        run = subprocess.run([nav, "match", "--map", gpkg, "--gps", gpx, "--route-out", route,
                              "--out", points], check=True, capture_output=True, text=True)
        print(run.stdout, end="")
        rows = list(csv.DictReader(open(points)))
        dist = sorted(float(r["distance_m"]) for r in rows if r["distance_m"])
        pieces = {r["piece"] for r in rows if r["piece"]}
        print(f"Newson & Krumm fixes 1068-2477: {len(rows)} fixes, {len(dist)} matched, "
              f"{len(pieces)} piece(s)")
        print(f"distance to road: median {statistics.median(dist):.2f} m, "
              f"95th pct {dist[int(0.95 * (len(dist) - 1))]:.2f} m, max {dist[-1]:.2f} m")
        nodes = list(csv.DictReader(open(route)))
        reference = os.path.join(tmp, "reference.csv")
        with open(reference, "w") as out:
            out.write("from_node_id,to_node_id\n")
            for a, b in zip(nodes, nodes[1:]):
                if a["piece"] == b["piece"] and a["osm_node_id"] != b["osm_node_id"]:
                    out.write(f"{a['osm_node_id']},{b['osm_node_id']}\n")
        print("sparse fixes against the 1-Hz match:")
        subprocess.run([nav, "eval", "--map", gpkg, "--gps", gpx, "--gt-route", reference,
                        "--every", "10,30,60,120"], check=True)


if __name__ == "__main__":
    main()
