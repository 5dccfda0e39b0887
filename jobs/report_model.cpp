#include "report_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <unordered_map>

#include "nav/core/angles.hpp"
#include "nav/core/drive_log.hpp"
#include "nav/core/drive_log_samples.hpp"
#include "nav/core/input_error.hpp"
#include "nav/core/plausibility.hpp"
#include "nav/core/route_score.hpp"
#include "nav/maps/geopackage.hpp"
#include "nav/maps/memory_road_network.hpp"
#include "score_print.hpp"

namespace nav::cli {
namespace {

/// Keeps at most `max` evenly spaced elements (the last one always).
template <class T>
void decimate(std::vector<T>& v, std::size_t max) {
  if (v.size() <= max || max < 2) return;
  std::vector<T> out;
  out.reserve(max);
  const double step = static_cast<double>(v.size() - 1) / static_cast<double>(max - 1);
  for (std::size_t i = 0; i < max; ++i) {
    out.push_back(v[static_cast<std::size_t>(std::lround(static_cast<double>(i) * step))]);
  }
  v.swap(out);
}

bool inOutage(const ReportOptions& o, double t) {
  for (const auto& [a, b] : o.outages) {
    if (t >= a && t < b) return true;
  }
  return false;
}

std::vector<TrackRow> readTrack(const std::string& path) {
  TrackCsvReader reader(path);
  std::vector<TrackRow> rows;
  TrackRow r;
  while (reader.next(r)) rows.push_back(r);
  return rows;
}

bool known(const TrackRow& r) { return std::isfinite(r.lat_deg) && std::isfinite(r.lon_deg); }

void grow(ReportModel& m, const LatLon& p) {
  m.min_lat = std::min(m.min_lat, p.lat_deg);
  m.max_lat = std::max(m.max_lat, p.lat_deg);
  m.min_lon = std::min(m.min_lon, p.lon_deg);
  m.max_lon = std::max(m.max_lon, p.lon_deg);
}

void calibrationAt(const TrackRow& r, ReportModel& m) {
  using C = TrackColumn;
  m.gyro_bias.push_back({r.time_s, r.get(C::kGyroBias)});
  m.odo_scale.push_back({r.time_s, r.get(C::kOdoScale)});
  m.mag_off_x.push_back({r.time_s, r.get(C::kMagOffX)});
  m.mag_off_y.push_back({r.time_s, r.get(C::kMagOffY)});
  m.mag_amp_x.push_back({r.time_s, r.get(C::kMagAmpX)});
  m.mag_amp_y.push_back({r.time_s, r.get(C::kMagAmpY)});
}

void statusAt(const TrackRow& r, ReportModel& m) {
  const std::string& c = r.compass_status;
  if (c == "gated" || c == "magnitude" || c == "disturbed")
    m.compass_rejected_t.push_back(r.time_s);
  if (r.gps_status == "rejected") m.gps_rejected_t.push_back(r.time_s);
  if (r.gps_status == "withheld") m.gps_withheld_t.push_back(r.time_s);
}

/// The compass ellipse estimated at the first row that knows it, and at the last row when the
/// compass was calibrated by then (an ellipse it never learned is no estimate to draw).
void ellipses(const std::vector<TrackRow>& rows, ReportModel& m) {
  const auto add = [&m](const TrackRow& e) {
    if (!(e.get(TrackColumn::kMagAmpX) > 0.0)) return;
    m.ellipses.push_back({e.time_s, e.get(TrackColumn::kMagOffX), e.get(TrackColumn::kMagOffY),
                          e.get(TrackColumn::kMagAmpX), e.get(TrackColumn::kMagAmpY)});
  };
  const auto first = std::find_if(rows.begin(), rows.end(), [](const TrackRow& r) {
    return r.get(TrackColumn::kMagAmpX) > 0.0;
  });
  if (first == rows.end()) return;
  add(*first);
  if (rows.back().compass_state.empty() || rows.back().compass_state == "calibrated") {
    add(rows.back());
  }
}

/// The estimated track, split where its source changes or its position is lost; a point each
/// 0.5 s; the calibration series; the ellipses at the start and the end.
void trackLayers(const ReportOptions& o, const std::vector<TrackRow>& rows, ReportModel& m) {
  double last_point_s = -1e300;
  bool in_outage = false;
  for (const TrackRow& r : rows) {
    calibrationAt(r, m);
    statusAt(r, m);
    if (!known(r)) {
      if (!m.track.empty()) m.track.back().points.clear(), m.track.emplace_back();
      continue;
    }
    const LatLon p{r.lat_deg, r.lon_deg};
    grow(m, p);
    if (m.track.empty() || m.track.back().source != r.source) {
      // The new piece starts where the last one ended: the line has no hole.
      ReportModel::TrackPiece piece{r.source, {}};
      if (!m.track.empty() && !m.track.back().points.empty()) {
        piece.points.push_back(m.track.back().points.back());
      }
      m.track.push_back(std::move(piece));
    }
    if (r.time_s - last_point_s >= 0.5) {
      m.track.back().points.push_back(p);
      last_point_s = r.time_s;
    }
    const bool out = inOutage(o, r.time_s);
    if (out && !in_outage) m.outage_track.emplace_back();
    if (out) m.outage_track.back().push_back(p);
    in_outage = out;
  }
  ellipses(rows, m);
}

/// The truth of a drive-log row against the estimate in force: true if the row has truth.
bool addTruth(const DriveLogRow& row, const TrackRow* est, TrackScorer& scorer,
              double& last_truth_s, ReportModel& m) {
  const double t = row.time_s();
  bool any = false;
  if (auto h = row.get(DriveColumn::kTrueHeading)) {
    any = true;
    const double e = est ? est->heading_deg : kNaN;
    const double sd = est ? est->heading_sd_deg : kNaN;
    scorer.addHeading(t, e, sd, *h);
    m.heading_error.push_back({t, wrap180Deg(e - *h)});
    m.heading_sd.push_back({t, sd});
  }
  if (!row.has(DriveColumn::kTrueLat)) return any;
  const LatLon truth{row.value(DriveColumn::kTrueLat), row.value(DriveColumn::kTrueLon)};
  const LatLon e = est ? LatLon{est->lat_deg, est->lon_deg} : LatLon{kNaN, kNaN};
  const double sd = est ? est->pos_sd_m : kNaN;
  scorer.addPosition(t, e, sd, truth);
  m.position_error.push_back({t, std::isfinite(e.lat_deg) ? geodesicDistanceM(e, truth) : kNaN});
  m.position_sd.push_back({t, sd});
  if (t - last_truth_s >= 0.5) {
    m.truth.push_back(truth);
    last_truth_s = t;
  }
  return true;
}

/// The drive log against the track row in force at each of its instants (eval's rule).
void driveLayers(const ReportOptions& o, const std::vector<TrackRow>& rows, ReportModel& m) {
  DriveLogReader reader(o.drive_path);
  TrackScorer scorer(o.scoring);
  DriveLogRow row;
  std::size_t k = 0;
  bool have_truth = false;
  double last_truth_s = -1e300;
  while (reader.next(row)) {
    ++m.drive_rows;
    const double t = row.time_s();
    while (k + 1 < rows.size() && rows[k + 1].time_s <= t) ++k;
    const TrackRow* est = !rows.empty() && rows[k].time_s <= t ? &rows[k] : nullptr;
    if (auto s = row.get(DriveColumn::kSpeed)) scorer.addSpeed(t, *s);
    if (auto c = compassFromRow(row)) m.compass.emplace_back(c->mag_x, c->mag_y);
    if (auto f = gpsFromRow(row); f && checkGpsFix(*f) == SampleCheck::kOk) {
      (inOutage(o, t) ? m.withheld_fixes : m.fixes).push_back({f->lat_deg, f->lon_deg});
      grow(m, {f->lat_deg, f->lon_deg});
    }
    if (addTruth(row, est, scorer, last_truth_s, m)) have_truth = true;
  }
  if (have_truth) m.scores = trackScoresJson(scorer);
}

/// The map's geometry of each directed OSM node pair, for drawing routes.
using SegmentLine = std::pair<LatLon, LatLon>;
struct SegmentHash {
  std::size_t operator()(const Segment& s) const {
    return std::hash<std::int64_t>()(s.first * 1000003 ^ s.second);
  }
};

std::vector<ReportModel::RouteLine> routeLines(
    const std::vector<Segment>& segments,
    const std::unordered_map<Segment, std::pair<SegmentLine, std::int64_t>, SegmentHash>& lines,
    const std::unordered_map<std::int64_t, std::pair<double, std::size_t>>& conf_by_way) {
  std::vector<ReportModel::RouteLine> out;
  std::optional<std::int64_t> last_to;
  for (const Segment& s : segments) {
    const auto it = lines.find(s);
    if (it == lines.end()) {
      last_to.reset();
      continue;
    }
    const auto& [line, way] = it->second;
    const auto c = conf_by_way.find(way);
    const double conf =
        c == conf_by_way.end() ? kNaN : c->second.first / static_cast<double>(c->second.second);
    if (!last_to || *last_to != s.first || out.back().confidence != conf) {
      out.push_back({conf, {line.first}});
    }
    out.back().points.push_back(line.second);
    last_to = s.second;
  }
  return out;
}

using SegmentLines = std::unordered_map<Segment, std::pair<SegmentLine, std::int64_t>, SegmentHash>;

bool inBox(const ReportModel& m, const LatLon& p, double pad_lat, double pad_lon) {
  return p.lat_deg > m.min_lat - pad_lat && p.lat_deg < m.max_lat + pad_lat &&
         p.lon_deg > m.min_lon - pad_lon && p.lon_deg < m.max_lon + pad_lon;
}

/// The roads within the drive's box (10 % around it) into `m`; every OSM node pair's line.
SegmentLines roadsAndSegments(const maps::RoadNetwork& net, ReportModel& m) {
  const double pad_lat = std::max((m.max_lat - m.min_lat) * 0.1, 0.002);
  const double pad_lon = std::max((m.max_lon - m.min_lon) * 0.1, 0.002);
  SegmentLines lines;
  for (std::size_t i = 0; i < net.edgeCount(); ++i) {
    const EdgeIndex e{static_cast<std::uint32_t>(i)};
    const maps::EdgeInfo& info = net.edge(e);
    const auto geom = net.geometry(e);
    const auto ids = net.osmNodes(e);
    std::vector<LatLon> pts;
    pts.reserve(geom.size());
    bool inside = false;
    for (const EastNorth& g : geom) {
      pts.push_back(net.frame().reverse(g));
      inside = inside || inBox(m, pts.back(), pad_lat, pad_lon);
    }
    for (std::size_t k = 0; ids.size() == pts.size() && k + 1 < ids.size(); ++k) {
      lines[{ids[k].value(), ids[k + 1].value()}] = {{pts[k], pts[k + 1]}, info.way_id.value()};
    }
    const bool first_of_pair = !info.has_reverse || info.reverse.value() > i;
    if (inside && first_of_pair) m.roads.push_back(std::move(pts));
  }
  return lines;
}

void mapLayers(const ReportOptions& o, const std::vector<TrackRow>& rows, ReportModel& m) {
  if (!o.map_path) return;
  const maps::MemoryRoadNetwork net(maps::readGeoPackage(*o.map_path));
  const SegmentLines lines = roadsAndSegments(net, m);
  std::unordered_map<std::int64_t, std::pair<double, std::size_t>> conf_by_way;
  for (const TrackRow& r : rows) {
    const double c = r.get(TrackColumn::kMatchConf);
    if (r.way_id == 0 || !std::isfinite(c)) continue;
    auto& [sum, n] = conf_by_way[r.way_id];
    sum += c;
    ++n;
  }
  if (o.route_path) m.route = routeLines(readRouteCsv(*o.route_path), lines, conf_by_way);
  if (o.gt_route_path) m.gt_route = routeLines(readTruthRouteCsv(*o.gt_route_path), lines, {});
}

nlohmann::json readSummary(const ReportOptions& o) {
  if (o.summary) return *o.summary;
  if (!o.summary_path) return nullptr;
  std::ifstream in(*o.summary_path);
  if (!in) throw InputError(*o.summary_path, 0, "cannot open the file");
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) {
    throw InputError(*o.summary_path, 0, "not a JSON object (give the output of run --json)");
  }
  return j;
}

/// Lengths of route lines, metres.
std::vector<double> lineLengths(const std::vector<ReportModel::RouteLine>& lines) {
  std::vector<double> out;
  for (const auto& l : lines) {
    double m = 0.0;
    for (std::size_t i = 1; i < l.points.size(); ++i) {
      m += geodesicDistanceM(l.points[i - 1], l.points[i]);
    }
    out.push_back(m);
  }
  return out;
}

/// With a ground-truth route: its missed and extra stretches against the matched route.
void truthStretches(const MatchedTrace& t, const SegmentLines& lines, ReportModel& m) {
  // Missed: truth segments the match does not drive; extra: matched ones the truth does not.
  const std::set<Segment> matched(t.route.begin(), t.route.end());
  const std::set<Segment> truth(t.truth.begin(), t.truth.end());
  std::vector<Segment> missed, extra;
  for (const Segment& s : t.truth) {
    if (!matched.count(s)) missed.push_back(s);
  }
  for (const Segment& s : t.route) {
    if (!truth.count(s)) extra.push_back(s);
  }
  m.missed = routeLines(missed, lines, {});
  m.extra = routeLines(extra, lines, {});
  m.missed_m = lineLengths(m.missed);
  m.extra_m = lineLengths(m.extra);
  m.gt_route = routeLines(t.truth, lines, {});
}

/// The match report's layers and series (ReportModel's match members) from `t`.
void matchLayers(const MatchedTrace& t, const SegmentLines& lines, ReportModel& m) {
  int last_piece = -1;
  for (std::size_t i = 0; i < t.fixes.size(); ++i) {
    const double time_s = i < t.times.size() ? t.times[i].t : kNaN;
    if (std::isfinite(t.snapped[i].lat_deg)) m.snapped.push_back(t.snapped[i]);
    if (i < t.off_road.size() && t.off_road[i]) m.offroad_fixes.push_back(t.fixes[i]);
    if (i < t.piece.size() && t.piece[i] >= 0) {
      if (last_piece >= 0 && t.piece[i] != last_piece) m.breaks.push_back(t.fixes[i]);
      last_piece = t.piece[i];
    }
    if (i < t.distance_m.size()) m.fix_distance_m.push_back({time_s, t.distance_m[i]});
    if (i < t.times.size()) m.fix_confidence.push_back({time_s, t.times[i].v});
    if (i < t.candidates.size()) m.fix_candidates.push_back({time_s, t.candidates[i]});
  }
  if (!t.truth.empty()) truthStretches(t, lines, m);
}

}  // namespace

ReportModel traceReport(const MatchedTrace& t, const maps::RoadNetwork& net) {
  ReportModel m;
  m.title = t.title;
  m.fixes = t.fixes;
  for (const LatLon& f : t.fixes) grow(m, f);
  if (!t.times.empty()) {
    m.first_s = t.times.front().t;
    m.last_s = t.times.back().t;
  }
  m.track.push_back({"map", {}});
  for (std::size_t i = 0; i < t.snapped.size(); ++i) {
    if (!std::isfinite(t.snapped[i].lat_deg)) {
      if (!m.track.back().points.empty()) m.track.push_back({"map", {}});
      continue;
    }
    m.track.back().points.push_back(t.snapped[i]);
  }
  m.track_rows = t.snapped.size();
  m.drive_rows = t.fixes.size();
  const SegmentLines lines = roadsAndSegments(net, m);
  std::unordered_map<std::int64_t, std::pair<double, std::size_t>> conf_by_way;
  for (const auto& [way, conf] : t.way_confidence) {
    auto& [sum, n] = conf_by_way[way];
    sum += conf;
    ++n;
  }
  m.route = routeLines(t.route, lines, conf_by_way);
  matchLayers(t, lines, m);
  decimate(m.fixes, ReportModel::kMaxPlotPoints);
  return m;
}

ReportModel loadReport(const ReportOptions& o) {
  ReportModel m;
  m.title = o.drive_path;
  const std::vector<TrackRow> rows = readTrack(o.track_path);
  if (rows.empty()) throw InputError(o.track_path, 0, "the track has no rows");
  m.track_rows = rows.size();
  m.first_s = rows.front().time_s;
  m.last_s = rows.back().time_s;
  m.summary = readSummary(o);
  trackLayers(o, rows, m);
  driveLayers(o, rows, m);
  if (m.min_lat > m.max_lat) {  // no position at all: a box around nothing
    m.min_lat = m.max_lat = m.min_lon = m.max_lon = 0.0;
  }
  mapLayers(o, rows, m);
  const std::size_t n = ReportModel::kMaxPlotPoints;
  for (auto* s : {&m.heading_error, &m.heading_sd, &m.position_error, &m.position_sd, &m.gyro_bias,
                  &m.odo_scale, &m.mag_off_x, &m.mag_off_y, &m.mag_amp_x, &m.mag_amp_y}) {
    decimate(*s, n);
  }
  decimate(m.compass, n);
  decimate(m.compass_rejected_t, n);
  decimate(m.gps_rejected_t, n);
  decimate(m.gps_withheld_t, n);
  decimate(m.fixes, n);
  decimate(m.withheld_fixes, n);
  decimate(m.truth, n);
  return m;
}

}  // namespace nav::cli
