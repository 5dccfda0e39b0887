#!/usr/bin/env python3
"""Convert the comma2k19 RAV4 segment into a navigator drive log (CSV v1).

Usage: convert_comma2k19.py SEGMENT_DIR OUT.csv

Axes (see docs/DATA.md): the phone's gyro is forward/right/down in rad/s, so the yaw rate
(positive turning right) is +gz_down in deg/s. The raw magnetometer (imu_mag_uncal.csv) is
forward/right/down; the drive log's mag_y points left, so mag_y = -my_right. Speed is the CAN
speed, GPS is the u-blox receiver (10 Hz), truth is the fused pose (heading_quat_deg is the body
heading). time_s counts from the first sample of any file.
"""
import csv
import math
import os
import sys


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    seg, out = sys.argv[1], sys.argv[2]
    gyro = read(os.path.join(seg, "imu_gyro.csv"))
    mag = read(os.path.join(seg, "imu_mag_uncal.csv"))
    speed = read(os.path.join(seg, "can_speed.csv"))
    gps = read(os.path.join(seg, "gnss_ublox.csv"))
    truth = read(os.path.join(seg, "ground_truth_pose.csv"))
    t0 = min(float(rows[0]["t"]) for rows in (gyro, mag, speed, gps, truth))

    cols = ["time_s", "yaw_rate_dps", "mag_x", "mag_y", "speed_mps", "gps_lat_deg",
            "gps_lon_deg", "gps_speed_mps", "gps_course_deg", "gps_alt_m", "true_lat_deg",
            "true_lon_deg", "true_heading_deg"]
    rows = {}

    def put(t, **cells):
        key = round(float(t) - t0, 4)
        rows.setdefault(key, {}).update(cells)

    for r in gyro:
        put(r["t"], yaw_rate_dps=f"{math.degrees(float(r['gz_down'])):.6f}")
    for r in mag:
        put(r["t"], mag_x=r["mx_fwd"], mag_y=f"{-float(r['my_right']):.6f}")
    for r in speed:
        put(r["t"], speed_mps=r["speed_mps"])
    for r in gps:
        put(r["t"], gps_lat_deg=r["lat"], gps_lon_deg=r["lon"], gps_speed_mps=r["speed_mps"],
            gps_course_deg=f"{float(r['bearing_deg']) % 360.0:.6f}", gps_alt_m=r["alt_m"])
    for r in truth:
        put(r["t"], true_lat_deg=r["lat"], true_lon_deg=r["lon"],
            true_heading_deg=f"{float(r['heading_quat_deg']) % 360.0:.6f}")

    tmp = out + ".tmp"
    with open(tmp, "w", newline="") as f:
        f.write("# drive-log v1\n")
        f.write("# source: comma2k19 (MIT, see LICENSE.comma2k19.txt), Toyota RAV4 on I-280, "
                "San Francisco, 2018-08-02\n")
        f.write(f"# time_s = device clock t - {t0:.4f}\n")
        w = csv.writer(f, lineterminator="\n")
        w.writerow(cols)
        for key in sorted(rows):
            cells = rows[key]
            w.writerow([f"{key:.4f}"] + [cells.get(c, "") for c in cols[1:]])
    os.replace(tmp, out)


if __name__ == "__main__":
    main()
