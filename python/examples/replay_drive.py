#!/usr/bin/env python3
"""Replays a drive log through the engine from Python (ctypes over libnavigator.so) and writes
one row per gyro row (per fix for a log without a gyro): time_s,lat_deg,lon_deg,heading_deg,heading_sd_deg,pos_sd_m,speed_mps,
way_id,match_conf, every number with 17 significant digits (the C example's format).

Usage: replay_drive.py DRIVE.csv[.gz] OUT.csv [--map MAP.gpkg] [--config FILE]
"""
import argparse
import sys

import navigator


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("drive")
    p.add_argument("out")
    p.add_argument("--map")
    p.add_argument("--config")
    a = p.parse_args()
    rows = 0
    with open(a.out, "w") as out:
        out.write("time_s,lat_deg,lon_deg,heading_deg,heading_sd_deg,pos_sd_m,speed_mps,way_id,"
                  "match_conf\n")
        for _, e in navigator.replay_drive_log(a.drive, a.map, a.config):
            out.write("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g\n" % (
                e.time_s, e.lat_deg, e.lon_deg, e.heading_deg, e.heading_sd_deg, e.pos_sd_m,
                e.speed_mps, e.way_id, e.match_conf))
            rows += 1
    print("replay_drive.py: %d rows (libnavigator %s)" % (rows, navigator.version()),
          file=sys.stderr)


if __name__ == "__main__":
    try:
        main()
    except navigator.NavigatorError as e:
        print("replay_drive.py: %s" % e, file=sys.stderr)
        sys.exit(2)
