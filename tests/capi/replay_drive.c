/* Replays a drive log (docs/INTERFACES.md) through the C ABI, compiled as C99: the C side of
 * the test that the C ABI gives the same track as `navigator run`.
 * Usage: replay_drive DRIVE.csv OUT.csv [MAP.gpkg|-] [CONFIG|-]
 * OUT.csv: time_s,lat_deg,lon_deg,heading_deg,heading_sd_deg,pos_sd_m,speed_mps,way_id,
 * match_conf, one row per drive-log row with a yaw rate (per row with a fix when the log has
 * no yaw_rate_dps column: the engine steps without a gyro), every number with 17 digits. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "navigator/navigator.h"

enum { kMaxCells = 64, kLine = 8192 };

static const char* const kNames[] = {"time_s",         "yaw_rate_dps", "mag_x",     "mag_y",
                                     "speed_mps",      "odometer_m",   "reverse",   "gps_lat_deg",
                                     "gps_lon_deg",    "gps_hdop",     "gps_acc_m", "gps_speed_mps",
                                     "gps_course_deg", "gps_alt_m"};
enum Col { T, W, MX, MY, V, ODO, REV, LAT, LON, HDOP, ACC, GSPD, GCRS, ALT, NCOL };

/* Splits `line` at commas in place; returns the number of cells. */
static int split(char* line, char** cells) {
  int n = 0;
  char* p = line;
  cells[n++] = p;
  for (; *p && n < kMaxCells; ++p) {
    if (*p == ',') {
      *p = '\0';
      cells[n++] = p + 1;
    } else if (*p == '\n' || *p == '\r') {
      *p = '\0';
      break;
    }
  }
  return n;
}

/* The value of column `c` in this row, or NaN when the cell is empty or the column absent. */
static double cell(char** cells, int n, const int* index, int c) {
  if (index[c] < 0 || index[c] >= n || cells[index[c]][0] == '\0') return NAN;
  return strtod(cells[index[c]], NULL);
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: replay_drive DRIVE.csv OUT.csv [MAP.gpkg|-] [CONFIG|-]\n");
    return 2;
  }
  const char* map = argc > 3 && strcmp(argv[3], "-") != 0 ? argv[3] : NULL;
  const char* config = argc > 4 && strcmp(argv[4], "-") != 0 ? argv[4] : NULL;
  FILE* in = fopen(argv[1], "r");
  FILE* out = fopen(argv[2], "w");
  if (!in || !out) {
    fprintf(stderr, "replay_drive: cannot open %s or %s\n", argv[1], argv[2]);
    return 2;
  }
  nav_engine* h = nav_engine_create(map, config);
  if (!h) {
    fprintf(stderr, "replay_drive: %s\n", nav_last_error(NULL));
    return 2;
  }
  static char line[kLine];
  char* cells[kMaxCells];
  int index[NCOL];
  int have_header = 0, reverse = 0;
  long rows = 0, refused = 0;
  fprintf(out,
          "time_s,lat_deg,lon_deg,heading_deg,heading_sd_deg,pos_sd_m,speed_mps,way_id,"
          "match_conf\n");
  while (fgets(line, sizeof line, in)) {
    if (line[0] == '#' || line[0] == '\n' || line[0] == '\r') continue;
    const int n = split(line, cells);
    if (!have_header) {
      for (int c = 0; c < NCOL; ++c) {
        index[c] = -1;
        for (int i = 0; i < n; ++i) {
          if (strcmp(cells[i], kNames[c]) == 0) index[c] = i;
        }
      }
      have_header = 1;
      continue;
    }
    const double t = cell(cells, n, index, T);
    const double w = cell(cells, n, index, W);
    int status = NAV_OK;
    if (!isnan(w)) status |= nav_push_gyro(h, t, w);
    const double r = cell(cells, n, index, REV);
    if (!isnan(r)) reverse = r != 0.0;
    const double odo = cell(cells, n, index, ODO);
    if (!isnan(odo)) status |= nav_push_odometer(h, t, odo, reverse);
    const double v = cell(cells, n, index, V);
    if (!isnan(v)) status |= nav_push_speed(h, t, v, reverse);
    const double mx = cell(cells, n, index, MX), my = cell(cells, n, index, MY);
    if (!isnan(mx)) status |= nav_push_compass(h, t, mx, my);
    const double lat = cell(cells, n, index, LAT);
    if (!isnan(lat)) {
      nav_gps_fix fix;
      nav_gps_fix_init(&fix);
      fix.time_s = t;
      fix.lat_deg = lat;
      fix.lon_deg = cell(cells, n, index, LON);
      fix.hdop = cell(cells, n, index, HDOP);
      fix.acc_m = cell(cells, n, index, ACC);
      fix.speed_mps = cell(cells, n, index, GSPD);
      fix.course_deg = cell(cells, n, index, GCRS);
      fix.alt_m = cell(cells, n, index, ALT);
      const int fix_status = nav_push_gps(h, &fix);
      if (fix_status == NAV_EINVAL) {
        ++refused; /* an implausible fix: refused and counted, as `navigator run` does */
      } else {
        status |= fix_status;
      }
    }
    if (status != NAV_OK) {
      fprintf(stderr, "replay_drive: %s\n", nav_last_error(h));
      return 1;
    }
    if (index[W] >= 0 ? isnan(w) : isnan(lat)) continue;
    nav_estimate e;
    if (nav_get_estimate(h, &e) != NAV_OK) return 1;
    fprintf(out, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%lld,%.17g\n", e.time_s, e.lat_deg,
            e.lon_deg, e.heading_deg, e.heading_sd_deg, e.pos_sd_m, e.speed_mps, e.way_id,
            e.match_conf);
    ++rows;
  }
  nav_engine_destroy(h);
  fclose(in);
  if (fclose(out) != 0) return 1;
  fprintf(stderr, "replay_drive: %ld rows, %ld fixes refused\n", rows, refused);
  return 0;
}
