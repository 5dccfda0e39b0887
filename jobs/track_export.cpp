#include "track_export.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>

namespace nav::cli {
namespace {

/// GPS's epoch, 1980-01-06: a drive-log time above it is taken as seconds since 1970.
constexpr double kGpsEpochS = 315964800.0;

std::string coord(const LatLon& p) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "[%.8f,%.8f]", p.lon_deg, p.lat_deg);
  return buf;
}

template <class Points, class Get>
std::string coords(const Points& pts, Get get) {
  std::string s = "[";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i) s += ',';
    s += coord(get(pts[i]));
  }
  return s + "]";
}

/// A FeatureCollection of `features` (already JSON objects, comma-separated).
void collection(std::ostream& o, const std::string& features) {
  o << "{\"type\":\"FeatureCollection\",\"features\":[" << features << "]}\n";
}

}  // namespace

TrackExport::TrackExport(std::vector<std::pair<double, double>> outages)
    : outages_(std::move(outages)) {}

bool TrackExport::inOutage(double t) const {
  for (const auto& [a, b] : outages_) {
    if (t >= a && t < b) return true;
  }
  return false;
}

void TrackExport::addTrack(double time_s, const Estimate& e) {
  const bool jumped = last_row_s_ && std::abs(time_s - *last_row_s_) > kBreakS;
  last_row_s_ = time_s;
  const bool outage = inOutage(time_s);
  if (!std::isfinite(e.lat_deg) || !std::isfinite(e.lon_deg)) {
    open_ = false;  // the position is lost: the next known one starts a segment
    return;
  }
  if (jumped || outage != last_in_outage_) open_ = false;
  last_in_outage_ = outage;
  if (!open_) {
    segments_.emplace_back();
    open_ = true;
  }
  std::vector<ExportPoint>& seg = segments_.back();
  if (!seg.empty() && time_s - seg.back().time_s < 1.0) return;  // a point a second
  seg.push_back({{e.lat_deg, e.lon_deg}, time_s, e.source});
}

void TrackExport::addFix(double time_s, const LatLon& p) { fixes_.push_back({p, time_s, {}}); }

std::string isoTime(double time_s, double day_utc_s) {
  const double t = time_s >= kGpsEpochS ? time_s : day_utc_s + time_s;
  const double whole = std::floor(t);
  const std::time_t secs = static_cast<std::time_t>(whole);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[96];
  const int ms = static_cast<int>(std::lround((t - whole) * 1000.0));
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, std::min(ms, 999));
  return buf;
}

std::string geoJsonSidePath(const std::string& path, const std::string& part) {
  if (path == "-") return "";
  for (const char* ext : {".geojson", ".json"}) {
    const std::string e(ext);
    if (path.size() > e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0) {
      return path.substr(0, path.size() - e.size()) + "." + part + e;
    }
  }
  return path + "." + part + ".json";
}

void writeGeoJsonTrack(std::ostream& o, const TrackExport& t, double day_utc_s) {
  std::string f;
  std::size_t index = 0;
  for (const auto& seg : t.segments()) {
    if (seg.size() < 2) continue;  // RFC 7946 3.1.4: a LineString has two or more positions
    if (!f.empty()) f += ',';
    f += R"({"type":"Feature","properties":{"layer":"estimated track","segment":)";
    f += std::to_string(index++);
    f += R"(,"start_time":")";
    f += isoTime(seg.front().time_s, day_utc_s);
    f += R"(","end_time":")";
    f += isoTime(seg.back().time_s, day_utc_s);
    f += R"(","times":[)";
    for (std::size_t i = 0; i < seg.size(); ++i) {
      if (i) f += ',';
      f += '"';
      f += isoTime(seg[i].time_s, day_utc_s);
      f += '"';
    }
    f += R"(],"sources":[)";
    for (std::size_t i = 0; i < seg.size(); ++i) {
      if (i) f += ',';
      f += '"';
      f += positionSourceName(seg[i].source);
      f += '"';
    }
    f += R"(]},"geometry":{"type":"LineString","coordinates":)";
    f += coords(seg, [](const ExportPoint& p) { return p.p; });
    f += "}}";
  }
  collection(o, f);
}

void writeGeoJsonFixes(std::ostream& o, const TrackExport& t, double day_utc_s) {
  std::string f;
  char num[32];
  for (const ExportPoint& x : t.fixes()) {
    if (!f.empty()) f += ',';
    std::snprintf(num, sizeof(num), "%.3f", x.time_s);
    f += R"({"type":"Feature","properties":{"layer":"GPS fixes","time":")";
    f += isoTime(x.time_s, day_utc_s);
    f += R"(","time_s":)";
    f += num;
    f += R"(},"geometry":{"type":"Point","coordinates":)";
    f += coord(x.p);
    f += "}}";
  }
  collection(o, f);
}

void writeGeoJsonRoute(std::ostream& o, const TrackExport& t) {
  std::string f;
  for (std::size_t i = 0; i < t.route().size(); ++i) {
    const auto& line = t.route()[i];
    if (line.size() < 2) continue;
    if (!f.empty()) f += ',';
    f += R"({"type":"Feature","properties":{"layer":"matched route","piece":)";
    f += std::to_string(i);
    f += R"(},"geometry":{"type":"LineString","coordinates":)";
    f += coords(line, [](const LatLon& p) { return p; });
    f += "}}";
  }
  collection(o, f);
}

void writeGpx(std::ostream& o, const TrackExport& t, double day_utc_s) {
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<gpx version=\"1.1\" creator=\"navigator\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n"
       "<trk><name>estimated track</name>\n";
  char buf[160];
  for (const auto& seg : t.segments()) {
    o << "<trkseg>\n";
    for (const ExportPoint& p : seg) {
      std::snprintf(buf, sizeof(buf), "<trkpt lat=\"%.8f\" lon=\"%.8f\"><time>%s</time></trkpt>\n",
                    p.p.lat_deg, p.p.lon_deg, isoTime(p.time_s, day_utc_s).c_str());
      o << buf;
    }
    o << "</trkseg>\n";
  }
  o << "</trk>\n</gpx>\n";
}

}  // namespace nav::cli
