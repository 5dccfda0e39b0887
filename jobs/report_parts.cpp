// The pieces both report pages draw with (report_parts.hpp).
#include "report_parts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "report_svg.hpp"

namespace nav::cli {
namespace {

constexpr const char* kStyle = R"CSS(
body{font:14px/1.4 system-ui,sans-serif;margin:16px auto;max-width:1000px;color:#222}
h1{font-size:20px}h2{font-size:16px;margin:24px 0 6px}
svg{width:100%;height:auto;background:#fff;border:1px solid #ccc}
svg.map{cursor:grab;background:#f6f5f0}
#compass-plot{max-width:420px}
.road{fill:none;stroke:#c8c4b8;stroke-width:1.2;vector-effect:non-scaling-stroke}
.truth{fill:none;stroke:#111;stroke-width:1.5;stroke-dasharray:4 3;vector-effect:non-scaling-stroke}
.track{fill:none;stroke-width:2.2;vector-effect:non-scaling-stroke}
.track.gps{stroke:#1f77b4}.track.map{stroke:#2ca02c}.track.dr{stroke:#ff7f0e}.track.none{stroke:#999}
.outage{fill:none;stroke:#d62728;stroke-opacity:.18;stroke-width:14;vector-effect:non-scaling-stroke}
.fix{fill:none;stroke:#9467bd;stroke-opacity:.6;stroke-width:3.5;stroke-linecap:round;vector-effect:non-scaling-stroke}
.fix.withheld{stroke:#d62728;stroke-opacity:.5}
.snapped{fill:none;stroke:#2ca02c;stroke-width:2;stroke-linecap:round;vector-effect:non-scaling-stroke}
.fix.offroad{stroke:#d62728;stroke-opacity:.9;stroke-width:5}
.break{fill:none;stroke:#000;stroke-width:9;stroke-linecap:square;vector-effect:non-scaling-stroke}
.missed{fill:none;stroke:#e377c2;stroke-width:6;stroke-opacity:.8;vector-effect:non-scaling-stroke}
.extra{fill:none;stroke:#17becf;stroke-width:6;stroke-opacity:.8;vector-effect:non-scaling-stroke}
.route{fill:none;stroke-width:5;stroke-opacity:.45;vector-effect:non-scaling-stroke}
.gt-route{fill:none;stroke:#000;stroke-opacity:.25;stroke-width:8;vector-effect:non-scaling-stroke}
.plot .grid{stroke:#eee}.plot .frame{fill:none;stroke:#999}.tick,.axis{font-size:11px;fill:#555}
.err{fill:none;stroke:#d62728;stroke-width:1.2}.sd{fill:#1f77b4;fill-opacity:.15}
.sdline{fill:none;stroke:#1f77b4;stroke-width:1}.cal{fill:none;stroke:#2ca02c;stroke-width:1.2}
.cal2{fill:none;stroke:#9467bd;stroke-width:1.2}.shade{fill:#d62728;fill-opacity:.08}
.reading{fill:none;stroke:#1f77b4;stroke-opacity:.35;stroke-width:2.5;stroke-linecap:round}.ellipse{fill:none;stroke-width:2}
.ellipse.start{stroke:#ff7f0e}.ellipse.end{stroke:#2ca02c}
table{border-collapse:collapse;margin:4px 0}td,th{border:1px solid #ddd;padding:2px 8px;text-align:left}
.legend span{display:inline-block;margin-right:14px}.legend i{display:inline-block;width:18px;height:4px;margin-right:4px;vertical-align:middle}
.note{color:#666;font-size:12px}
.strip-0{stroke:#ff7f0e}.strip-1{stroke:#d62728}.strip-2{stroke:#999}
)CSS";

// Pan (drag) and zoom (wheel, buttons) of the map by its viewBox; double click resets.
constexpr const char* kScript = R"JS(
(function(){var s=document.getElementById('map-svg');if(!s)return;
var b0=s.getAttribute('viewBox').split(' ').map(Number),b=b0.slice(),drag=null;
function set(){s.setAttribute('viewBox',b.join(' '));}
function zoom(f,cx,cy){var nw=b[2]*f,nh=b[3]*f;b=[cx-(cx-b[0])*f,cy-(cy-b[1])*f,nw,nh];set();}
function at(e){var r=s.getBoundingClientRect();return[b[0]+(e.clientX-r.left)/r.width*b[2],b[1]+(e.clientY-r.top)/r.height*b[3]];}
s.addEventListener('wheel',function(e){e.preventDefault();var p=at(e);zoom(e.deltaY<0?0.8:1.25,p[0],p[1]);},{passive:false});
s.addEventListener('mousedown',function(e){drag=[e.clientX,e.clientY,b[0],b[1]];});
window.addEventListener('mouseup',function(){drag=null;});
s.addEventListener('mousemove',function(e){if(!drag)return;var r=s.getBoundingClientRect();
b[0]=drag[2]-(e.clientX-drag[0])/r.width*b[2];b[1]=drag[3]-(e.clientY-drag[1])/r.height*b[3];set();});
s.addEventListener('dblclick',function(){b=b0.slice();set();});
document.getElementById('zoom-in').onclick=function(){zoom(0.7,b[0]+b[2]/2,b[1]+b[3]/2);};
document.getElementById('zoom-out').onclick=function(){zoom(1/0.7,b[0]+b[2]/2,b[1]+b[3]/2);};
document.getElementById('zoom-reset').onclick=function(){b=b0.slice();set();};})();
)JS";

class MapProjection {
 public:
  explicit MapProjection(const ReportModel& m) {
    lat0_ = 0.5 * (m.min_lat + m.max_lat);
    lon0_ = 0.5 * (m.min_lon + m.max_lon);
    coslat_ = std::cos(lat0_ * M_PI / 180.0);
    const double w = std::max((m.max_lon - m.min_lon) * coslat_, 1e-6);
    const double h = std::max(m.max_lat - m.min_lat, 1e-6);
    scale_ = std::min(940.0 / w, 700.0 / h);
    width_ = 1000.0;
    height_ = std::clamp(h * scale_ + 60.0, 300.0, 760.0);
  }
  std::pair<double, double> operator()(const LatLon& p) const {
    return {width_ / 2 + (p.lon_deg - lon0_) * coslat_ * scale_,
            height_ / 2 - (p.lat_deg - lat0_) * scale_};
  }
  double width() const { return width_; }
  double height() const { return height_; }

 private:
  double lat0_, lon0_, scale_, coslat_, width_, height_;
};

std::string polyline(const MapProjection& proj, const std::vector<LatLon>& pts,
                     const std::string& cls, const std::string& extra = "") {
  if (pts.size() < 2) return "";
  std::vector<std::pair<double, double>> xy;
  xy.reserve(pts.size());
  for (const LatLon& p : pts) xy.push_back(proj(p));
  std::string s = "<polyline class=\"" + cls + "\"" + extra + " points=\"";
  appendPoints(s, xy);
  return s + "\"/>";
}

/// Red (0) to green (1).
std::string confidenceColour(double c) {
  if (!std::isfinite(c)) return "#777";
  const int r = static_cast<int>(std::lround(220 * (1 - c))),
            g = static_cast<int>(std::lround(170 * c));
  char buf[16];
  std::snprintf(buf, sizeof(buf), "#%02x%02x30", r, g);
  return buf;
}

std::string dots(const MapProjection& proj, const std::vector<LatLon>& pts,
                 const std::string& cls) {
  return dotPath(proj, pts, cls);
}

/// Every road in one path element (data-count: how many roads): one element to lay out.
std::string roadsPath(const MapProjection& proj, const std::vector<std::vector<LatLon>>& roads) {
  if (roads.empty()) return "";
  std::string s = "<path class=\"road\" data-count=\"" + std::to_string(roads.size()) + "\" d=\"";
  char buf[48];
  for (const auto& r : roads) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const auto [x, y] = proj(r[i]);
      std::snprintf(buf, sizeof(buf), "%c%.1f %.1f", i == 0 ? 'M' : 'L', x, y);
      s += buf;
    }
  }
  return s + "\"/>";
}

}  // namespace

const char* reportStyle() { return kStyle; }
const char* reportScript() { return kScript; }

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

/// The map's plane: equirectangular about the box's middle, 1000 units wide.
std::string mapSvg(const ReportModel& m) {
  const MapProjection proj(m);
  char box[64];
  std::snprintf(box, sizeof(box), "0 0 %.0f %.0f", proj.width(), proj.height());
  std::string s = std::string("<svg class=\"map\" id=\"map-svg\" viewBox=\"") + box +
                  "\" role=\"img\"><title>map</title><g id=\"roads\">";
  s += roadsPath(proj, m.roads);
  s += "</g><g id=\"outages\">";
  for (const auto& o : m.outage_track) s += polyline(proj, o, "outage");
  // The track under the thinner lines it is judged by: the routes, the fixes and the dashed
  // truth are drawn over it (at the default zoom they hid under it).
  s += "</g><g id=\"track\">";
  for (const auto& p : m.track) {
    s += polyline(proj, p.points, "track " + (p.source.empty() ? std::string("none") : p.source));
  }
  s += "</g><g id=\"gt-route\">";
  for (const auto& r : m.gt_route) s += polyline(proj, r.points, "gt-route");
  s += "</g><g id=\"route\">";
  for (const auto& r : m.route) {
    s += polyline(proj, r.points, "route", " stroke=\"" + confidenceColour(r.confidence) + "\"");
  }
  s += "</g><g id=\"missed\">";
  for (const auto& r : m.missed) s += polyline(proj, r.points, "missed");
  s += "</g><g id=\"extra\">";
  for (const auto& r : m.extra) s += polyline(proj, r.points, "extra");
  s += "</g><g id=\"fixes\">";
  s += dots(proj, m.fixes, "fix") + dots(proj, m.withheld_fixes, "fix withheld");
  s += dots(proj, m.snapped, "snapped") + dots(proj, m.offroad_fixes, "fix offroad");
  s += dots(proj, m.breaks, "break");
  s += "</g><g id=\"truth\">" + polyline(proj, m.truth, "truth");
  return s + "</g></svg>";
}

/// A number as a reader wants it: whole metres and seconds in full (15432.7, not 1.543e+04),
/// small ones to four significant digits.
std::string readableNumber(double x) {
  char buf[40];
  const double a = std::abs(x);
  std::snprintf(buf, sizeof(buf), a >= 1e4 && a < 1e12 ? "%.1f" : "%.4g", x);
  return buf;
}

/// Rows of `j` flattened: "a.b.c" -> value (numbers and strings); an array of objects (the
/// outages) a row per member of each ("truth.outages[0].end_error_m").
void flatten(const nlohmann::json& j, const std::string& prefix, std::string& rows) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), rows);
    }
    return;
  }
  if (j.is_array() && !j.empty() && j.front().is_object()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      flatten(j[i], prefix + "[" + std::to_string(i) + "]", rows);
    }
    return;
  }
  std::string v;
  if (j.is_number_float()) {
    v = readableNumber(j.get<double>());
  } else {
    v = j.is_string() ? j.get<std::string>() : j.dump();
  }
  if (v.size() > 120) v = v.substr(0, 117) + "...";
  rows += "<tr><td>" + escape(prefix) + "</td><td>" + escape(v) + "</td></tr>";
}

}  // namespace nav::cli
