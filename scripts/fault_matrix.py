#!/usr/bin/env python3
"""The fault matrix: every bundled real drive and the two independent heading drives, clean and
under each named fault of `navigator perturb`, replayed by `navigator run` and scored by
`navigator eval` against the drive's truth (removed before the run).

Usage: fault_matrix.py [--navigator BIN] [--json OUT.json] [--only DRIVE] [--keep DIR]

Prints one row per cell: position RMS against the raw fixes' RMS (both against the truth), the
outage's drift, heading RMS and max, the share of rows within 1/2/3 reported sd (heading and
position), and the seconds the position took to come back within 2 m (or half) of the clean
run's error after a transient fault. An outage's rows are left out of the RMS compared with the
raw fixes' (there are none then; its drift is the figure). The Kubicka trace has no position
truth: its errors are the distance across the hand-corrected true route (the error along the
road is not seen), for the engine's rows and the raw fixes alike, and the route is scored too.

Faults are drawn reproducibly (--seed 1). Figures are from the engine as it is built; the
bars the test asserts (tests/apps/fault_matrix_test.cpp) are issue 23's.
"""
import argparse
import bisect
import csv
import gzip
import json
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DATA = os.path.join(ROOT, "tests", "data")
TRUTH = ("true_lat_deg", "true_lon_deg", "true_heading_deg")

# The drives: the log, what `run` needs, the heading's scoring start, and the faults that make
# sense for its sensors (a fault on a sensor the log lacks is no cell). Times are seconds from
# the log's first row.
DRIVES = {
    "rav4": {
        "log": "rav4_i280.csv", "run": ["--date", "2018-08-02"], "score_after": 2,
        "faults": ["first-fix:15,32,38.66", "jump:20,20,75", "multipath:10,40,15,20",
                   "outage:20:50", "speed-stuck:20:40", "speed-zero-in-gps", "gyro-scale:0.02",
                   "gyro-bias-step:30,0.3", "compass-burst:25,10,20", "compass-cold",
                   "acc-optimistic:3"],
        "good_fixes": True,
    },
    "berlin": {
        "log": "berlin/berlin_potsdamer_platz.csv", "run": [], "score_after": 60,
        "faults": ["first-fix:15,32,38.66", "jump:100,20,75,36.87", "multipath:100,60,20,20",
                   "outage:100:160", "speed-stuck:100:130", "gyro-scale:0.02",
                   "gyro-bias-step:150,0.3", "acc-optimistic:3"],
        "good_fixes": False,
    },
    "kubicka": {
        "gpx": "kubicka/00000000.gpx", "run": [], "score_after": 0,
        "faults": ["first-fix:15,32,38.66", "jump:300,20,75", "multipath:300,60,15,20",
                   "speed-zero-in-gps", "acc-optimistic:3"],
        "good_fixes": True,
    },
    "magnet-step": {
        "log": "independent-heading/cold-start-magnet-step.csv.gz",
        "run": ["--declination-deg", "-7.4"], "score_after": 120,
        "faults": ["gyro-scale:0.01", "gyro-bias-step:900,0.2", "compass-burst:600,20,15",
                   "compass-cold:8", "speed-stuck:1200:1260"],
        "good_fixes": None,
    },
    "body-effect": {
        "log": "independent-heading/cold-start-body-effect.csv.gz",
        "run": ["--declination-deg", "-7.4"], "score_after": 120,
        "faults": ["gyro-scale:0.01", "gyro-bias-step:900,0.2", "compass-burst:600,20,15",
                   "compass-cold:8", "speed-stuck:1200:1260"],
        "good_fixes": None,
    },
}


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit("fault_matrix: %s failed (%d):\n%s%s" % (" ".join(cmd), r.returncode, r.stdout,
                                                         r.stderr))
    return r.stdout


def read_rows(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def write_rows(path, rows, columns):
    with open(path, "w", newline="") as f:
        f.write("# drive-log v1\n")
        w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        w.writerows(rows)


def gpx_to_log(gpx, out):
    """The Kubicka trace as a drive log of positions only, and its fixes as the reference."""
    ns = {"g": "http://www.topografix.com/GPX/1/1"}
    rows, t0 = [], None
    for p in ET.parse(gpx).getroot().iterfind(".//g:trkpt", ns):
        t = p.find("g:time", ns).text
        h, m, s = t[11:19].split(":")
        sec = int(h) * 3600 + int(m) * 60 + float(s)
        t0 = sec if t0 is None else t0
        rows.append({"time_s": "%.3f" % (sec - t0), "gps_lat_deg": p.get("lat"),
                     "gps_lon_deg": p.get("lon")})
    write_rows(out, rows, ["time_s", "gps_lat_deg", "gps_lon_deg"])
    return rows


class RouteLine:
    """The true route as a polyline of its nodes (from the map), for distances across it."""

    def __init__(self, gpkg, gt_csv):
        import sqlite3
        db = sqlite3.connect("file:%s?mode=ro" % gpkg, uri=True)
        nodes = dict((r[0], (r[1], r[2])) for r in db.execute("SELECT node_id, lat, lon FROM nodes"))
        seq = [(int(r["from_node_id"]), int(r["to_node_id"])) for r in read_rows(gt_csv)]
        pts = [nodes[seq[0][0]]] + [nodes[b] for _, b in seq]
        self.lat0, self.lon0 = pts[0]
        self.xy = [self._xy(lat, lon) for lat, lon in pts]

    def _xy(self, lat, lon):
        k = 111320.0
        return ((lon - self.lon0) * k * math.cos(math.radians(self.lat0)), (lat - self.lat0) * k)

    def distance(self, lat, lon):
        px, py = self._xy(lat, lon)
        best = float("inf")
        for (ax, ay), (bx, by) in zip(self.xy, self.xy[1:]):
            dx, dy = bx - ax, by - ay
            L = dx * dx + dy * dy
            u = 0.0 if L == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / L))
            best = min(best, math.hypot(px - ax - u * dx, py - ay - u * dy))
        return best


def metres(a_lat, a_lon, b_lat, b_lon):
    k = 111320.0
    return math.hypot((a_lat - b_lat) * k, (a_lon - b_lon) * k * math.cos(math.radians(b_lat)))


def rms(values):
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else float("nan")


def raw_rms(rows, ref, line=None):
    """RMS of the log's fixes against the reference (lat, lon) at their times (across the
    true route when there is one)."""
    times = [t for t, _, _ in ref]
    e2 = []
    for r in rows:
        if not r.get("gps_lat_deg"):
            continue
        if line:
            e2.append(line.distance(float(r["gps_lat_deg"]), float(r["gps_lon_deg"])))
            continue
        t = float(r["time_s"])
        k = min(bisect.bisect_left(times, t), len(times) - 1)
        if abs(times[k] - t) > 0.5:
            continue
        e2.append(metres(float(r["gps_lat_deg"]), float(r["gps_lon_deg"]), ref[k][1], ref[k][2]))
    return rms(e2)


def errors_over_time(track, ref, line=None):
    """Position error of the track row in force at each reference instant (across the true
    route when there is one): {time: metres}."""
    rows = read_rows(track)
    ts = [float(r["time_s"]) for r in rows]
    out = {}
    for t, lat, lon in ref:
        k = bisect.bisect_right(ts, t) - 1
        if k >= 0 and rows[k]["lat_deg"]:
            la, lo = float(rows[k]["lat_deg"]), float(rows[k]["lon_deg"])
            out[t] = line.distance(la, lo) if line else metres(la, lo, lat, lon)
    return out


def outage_of(fault):
    if fault and fault.startswith("outage:"):
        a, b = fault.split(":")[1:3]
        return float(a), float(b)
    return None


def recovery_s(fault, clean_err, fault_err, t0):
    """Seconds after a transient fault ends until the error is back near the clean run's."""
    name, _, args = fault.partition(":")
    if name in ("first-fix",):
        end = float(args.split(",")[0])
    elif name in ("jump", "multipath", "compass-burst"):
        a = args.split(",")
        end = float(a[0]) + float(a[1])
    elif name in ("outage", "speed-stuck"):
        end = float(args.split(":")[1])
    else:
        return None
    times = sorted(t for t in fault_err if t in clean_err and t - t0 >= end)
    for i, t in enumerate(times):
        ok = all(abs(fault_err[u] - clean_err[u]) <= max(2.0, 0.5 * clean_err[u])
                 for u in times[i:] if u - t <= 5.0)
        if ok:
            return t - t0 - end
    return float("inf")


def score(nav, drive, cfg, log, ref_rows, track, fault, work):
    truth_log = cfg["truth_log"]
    cmd = [nav, "eval", "--json", "--track", track, "--drive", truth_log,
           "--score-after", str(cfg["score_after"])]
    if fault and fault.startswith("outage:"):
        cmd += ["--outage", fault.split(":", 1)[1]]
    e = json.loads(run(cmd))
    cell = {
        "drive": drive, "fault": fault or "clean",
        # a figure over no samples is null (its reason in "not_scored")
        "heading_rms_deg": e["heading_error_deg"]["rms"] if e["heading_error_deg"] else None,
        "heading_max_deg": e["heading_error_deg"]["max"] if e["heading_error_deg"] else None,
        "heading_within": [e["heading_consistency"][k] for k in ("within_1sd", "within_2sd",
                                                               "within_3sd")]
        if e["heading_consistency"]["count"] else None,
        "position_rms_m": e["position_error_m"]["rms"] if e["position_error_m"] else None,
        "position_within": [e["position_consistency"][k] for k in ("within_1sd", "within_2sd",
                                                                 "within_3sd")]
        if e["position_consistency"]["count"] else None,
        "outage_drift": e["outages"][0]["drift_fraction"] if e["outages"] else None,
    }
    cell["raw_gps_rms_m"] = raw_rms(read_rows(log), cfg["ref"], cfg.get("line"))
    return cell


def run_drive(nav, drive, cfg, work, seed):
    os.makedirs(work, exist_ok=True)
    if "gpx" in cfg:
        clean_log = os.path.join(work, "clean.csv")
        rows = gpx_to_log(os.path.join(DATA, cfg["gpx"]), clean_log)
        # The reference: the clean fixes, written as truth columns.
        for r in rows:
            r["true_lat_deg"], r["true_lon_deg"] = r["gps_lat_deg"], r["gps_lon_deg"]
        truth_log = os.path.join(work, "truth.csv")
        write_rows(truth_log, rows, ["time_s", "gps_lat_deg", "gps_lon_deg", "true_lat_deg",
                                     "true_lon_deg"])
        source = clean_log
        cfg["map"] = os.path.join(work, "map.gpkg")
        run([nav, "import", "--quiet", "--osm", os.path.join(DATA, "kubicka",
                                                              "derived_00000000.osm.pbf"),
             "--out", cfg["map"]])
        cfg["line"] = RouteLine(cfg["map"], os.path.join(DATA, "kubicka", "gt_route_nodes.csv"))
    else:
        truth_log = os.path.join(DATA, cfg["log"])
        source = truth_log
    cfg["truth_log"] = truth_log
    truth_rows = read_rows(truth_log)
    cfg["ref"] = [(float(r["time_s"]), float(r["true_lat_deg"]), float(r["true_lon_deg"]))
                  for r in truth_rows if r.get("true_lat_deg")]
    t0 = float(truth_rows[0]["time_s"])
    cells, clean_err = [], None
    for fault in [None] + cfg["faults"]:
        name = (fault or "clean").replace(":", "_").replace(",", "_")
        log = os.path.join(work, name + ".csv")
        cmd = [nav, "perturb", "--quiet", "--drive", source, "--out", log, "--seed", str(seed)]
        if fault:
            run(cmd + ["--fault", fault])
        else:
            log = source
        # The truth leaves the log before the run.
        stripped = os.path.join(work, name + ".notruth.csv")
        rows = read_rows(log)
        columns = [c for c in rows[0].keys() if c not in TRUTH]
        write_rows(stripped, rows, columns)
        track = os.path.join(work, name + ".track.csv")
        runcmd = [nav, "run", "--quiet", "--drive", stripped, "--out", track] + cfg["run"]
        if cfg.get("map"):
            route = os.path.join(work, name + ".route.csv")
            runcmd += ["--map", cfg["map"], "--route-out", route]
        run(runcmd)
        cell = score(nav, drive, cfg, log, truth_rows, track, fault, work)
        if cfg.get("map"):
            ev = json.loads(run([nav, "eval", "--json", "--map", cfg["map"], "--route", route,
                                 "--gt-route", os.path.join(DATA, "kubicka",
                                                            "gt_route_nodes.csv")]))
            cell["route_accuracy"] = ev["route_accuracy"]
        err = errors_over_time(track, cfg["ref"], cfg.get("line"))
        out = outage_of(fault)
        kept = [e for t, e in err.items() if not out or not (out[0] <= t - t0 < out[1])]
        # The RMS the raw fixes' is compared with: across the route on Kubicka, outside an
        # outage elsewhere.
        cell["position_rms_compared_m"] = rms(kept) if (cfg.get("line") or out) else \
            cell["position_rms_m"]
        if fault is None:
            clean_err = err
        elif clean_err:
            cell["recover_s"] = recovery_s(fault, clean_err, err, t0)
        cell["good_fixes"] = cfg["good_fixes"]
        cells.append(cell)
    return cells


def fmt(v, spec="%.2f"):
    if v is None:
        return "-"
    if isinstance(v, float) and math.isinf(v):
        return "never"
    return spec % v


def print_table(cells):
    print("| drive | fault | position RMS / raw GPS, m | outage drift | heading RMS / max, deg "
          "| heading within 1/2/3 sd | position within 1/2/3 sd | recover, s |")
    print("|---|---|---|---|---|---|---|---|")
    for c in cells:
        pw = c["position_within"]
        hw = c["heading_within"]
        pos = "-" if c["position_rms_m"] is None else "%.2f / %s" % (
            c["position_rms_compared_m"], fmt(c.get("raw_gps_rms_m")))
        if "route_accuracy" in c:
            pos += " (route %.4f)" % c["route_accuracy"]
        print("| %s | %s | %s | %s | %s / %s | %s | %s | %s |" % (
            c["drive"], c["fault"], pos,
            "-" if c["outage_drift"] is None else "%.2f %%" % (100 * c["outage_drift"]),
            fmt(c["heading_rms_deg"]), fmt(c["heading_max_deg"]),
            "-" if hw is None else "/".join("%.1f" % (100 * x) for x in hw),
            "-" if pw is None else "/".join("%.1f" % (100 * x) for x in pw),
            fmt(c.get("recover_s"), "%.1f")))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--navigator", default=os.path.join(ROOT, "build", "release", "apps",
                                                        "navigator"))
    ap.add_argument("--json", help="also write the cells as JSON")
    ap.add_argument("--only", help="one drive: " + ", ".join(DRIVES))
    ap.add_argument("--keep", help="keep the logs and tracks in this folder")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    work = a.keep or tempfile.mkdtemp(prefix="fault-matrix-")
    cells = []
    for drive, cfg in DRIVES.items():
        if a.only and drive != a.only:
            continue
        cells += run_drive(a.navigator, drive, dict(cfg), os.path.join(work, drive), a.seed)
    print_table(cells)
    if a.json:
        def finite(v):  # JSON has no inf or NaN: null ("never" recovered, not measured)
            if isinstance(v, float) and not math.isfinite(v):
                return None
            if isinstance(v, list):
                return [finite(x) for x in v]
            return v
        with open(a.json, "w") as f:
            json.dump([{k: finite(v) for k, v in c.items()} for c in cells], f, indent=1)
    if not a.keep:
        subprocess.run(["rm", "-rf", work])


if __name__ == "__main__":
    main()
