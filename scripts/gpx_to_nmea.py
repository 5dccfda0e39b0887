#!/usr/bin/env python3
"""Converts a GPX track to NMEA 0183 as a receiver writes it (u-blox order: RMC, VTG, GGA per
epoch, GN talker, status A, quality 1), speed and course over ground from the points' motion
(geodesic, spherical approximation), positions with 5 decimals of minutes (~2 cm).

Used to make tests/data/kubicka/00000000.nmea (the gpsfake replay of `navigator live`).
Usage: gpx_to_nmea.py IN.gpx OUT.nmea
"""
import calendar
import math
import sys
import time
import xml.etree.ElementTree as ET

R = 6371008.8


def points(path):
    root = ET.parse(path).getroot()
    ns = root.tag.split("}")[0] + "}" if root.tag.startswith("{") else ""
    for p in root.iter(ns + "trkpt"):
        t = p.find(ns + "time").text
        ts = calendar.timegm(time.strptime(t[:19], "%Y-%m-%dT%H:%M:%S"))
        yield ts, float(p.get("lat")), float(p.get("lon"))


def motion(a, b):
    """Distance (m) and initial bearing (deg) from a to b."""
    la1, lo1, la2, lo2 = map(math.radians, (a[1], a[2], b[1], b[2]))
    d = 2 * R * math.asin(math.sqrt(math.sin((la2 - la1) / 2) ** 2 +
                                    math.cos(la1) * math.cos(la2) * math.sin((lo2 - lo1) / 2) ** 2))
    y = math.sin(lo2 - lo1) * math.cos(la2)
    x = math.cos(la1) * math.sin(la2) - math.sin(la1) * math.cos(la2) * math.cos(lo2 - lo1)
    return d, math.degrees(math.atan2(y, x)) % 360.0


def angle(deg, digits, pos, neg):
    a = abs(deg)
    whole = int(a)
    minutes = (a - whole) * 60.0
    return "%0*d%08.5f" % (digits, whole, minutes), pos if deg >= 0 else neg


def sentence(body):
    s = 0
    for c in body:
        s ^= ord(c)
    return "$%s*%02X\r\n" % (body, s)


def main(src, dst):
    pts = list(points(src))
    with open(dst, "w", newline="") as out:
        for i, p in enumerate(pts):
            d, course = motion(pts[i - 1], p) if i > 0 else (0.0, 0.0)
            dt = p[0] - pts[i - 1][0] if i > 0 else 1
            knots = d / dt * 3600.0 / 1852.0 if dt > 0 else 0.0
            tm = time.gmtime(p[0])
            hms = time.strftime("%H%M%S", tm) + ".00"
            dmy = time.strftime("%d%m%y", tm)
            lat, ns = angle(p[1], 2, "N", "S")
            lon, ew = angle(p[2], 3, "E", "W")
            out.write(sentence("GNRMC,%s,A,%s,%s,%s,%s,%.3f,%.2f,%s,,,A"
                               % (hms, lat, ns, lon, ew, knots, course, dmy)))
            out.write(sentence("GNVTG,%.2f,T,,M,%.3f,N,%.3f,K,A" % (course, knots, knots * 1.852)))
            out.write(sentence("GNGGA,%s,%s,%s,%s,%s,1,12,0.9,0.0,M,0.0,M,,"
                               % (hms, lat, ns, lon, ew)))
    print("gpx_to_nmea: %d epochs -> %s" % (len(pts), dst), file=sys.stderr)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
