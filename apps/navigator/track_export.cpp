#include "track_export.hpp"

#include <cstdio>

namespace nav::cli {
namespace {
std::string coord(const LatLon& p) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "[%.8f,%.8f]", p.lon_deg, p.lat_deg);
  return buf;
}
std::string coords(const std::vector<LatLon>& pts) {
  std::string s = "[";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i) s += ',';
    s += coord(pts[i]);
  }
  return s + "]";
}
}  // namespace

void writeGeoJson(std::ostream& o, const TrackExport& t) {
  const auto feature = [&o](const char* layer, const char* type, const std::string& coordinates,
                            std::size_t count) {
    o << "{\"type\":\"Feature\",\"properties\":{\"layer\":\"" << layer << "\",\"count\":" << count
      << "},\"geometry\":{\"type\":\"" << type << "\",\"coordinates\":" << coordinates << "}}";
  };
  o << "{\"type\":\"FeatureCollection\",\"features\":[";
  // RFC 7946 3.1.4: a LineString has two or more positions.
  if (t.track.size() >= 2) {
    feature("estimated track", "LineString", coords(t.track), t.track.size());
    o << ',';
  }
  feature("GPS fixes", "MultiPoint", coords(t.fixes), t.fixes.size());
  if (!t.route.empty()) {
    std::string lines = "[";
    for (std::size_t i = 0; i < t.route.size(); ++i) {
      if (i) lines += ',';
      lines += coords(t.route[i]);
    }
    o << ',';
    feature("matched route", "MultiLineString", lines + "]", t.route.size());
  }
  o << "]}\n";
}

void writeGpx(std::ostream& o, const TrackExport& t) {
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<gpx version=\"1.1\" creator=\"navigator\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n"
       "<trk><name>estimated track</name><trkseg>\n";
  char buf[96];
  for (const LatLon& p : t.track) {
    std::snprintf(buf, sizeof(buf), "<trkpt lat=\"%.8f\" lon=\"%.8f\"/>\n", p.lat_deg, p.lon_deg);
    o << buf;
  }
  o << "</trkseg></trk>\n</gpx>\n";
}

}  // namespace nav::cli
