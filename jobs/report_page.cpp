#include "report_page.hpp"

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

/// Points as one path of zero-length strokes with round caps: one element for thousands of
/// dots, so that the page renders quickly. `data-count` tells how many.
template <class Project, class Points>
std::string dotPath(const Project& proj, const Points& pts, const std::string& cls) {
  if (pts.empty()) return "";
  std::string s =
      "<path class=\"" + cls + "\" data-count=\"" + std::to_string(pts.size()) + "\" d=\"";
  char buf[48];
  for (const auto& p : pts) {
    const auto [x, y] = proj(p);
    std::snprintf(buf, sizeof(buf), "M%.1f %.1fh0", x, y);
    s += buf;
  }
  return s + "\"/>";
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
  s += "</g><g id=\"fixes\">";
  s += dots(proj, m.fixes, "fix") + dots(proj, m.withheld_fixes, "fix withheld");
  s += "</g><g id=\"truth\">" + polyline(proj, m.truth, "truth");
  return s + "</g></svg>";
}

std::string compassSvg(const ReportModel& m) {
  double r = 1.0;
  for (const auto& [x, y] : m.compass) r = std::max({r, std::abs(x), std::abs(y)});
  for (const auto& e : m.ellipses) {
    r = std::max({r, std::abs(e.cx) + e.ax, std::abs(e.cy) + e.ay});
  }
  r *= 1.1;
  const double k = 200.0 / r;  // 400 x 400, origin in the middle; y axis (left) up
  std::string s =
      "<svg class=\"plot\" id=\"compass-plot\" viewBox=\"0 0 400 400\" role=\"img\">"
      "<title>compass readings</title><line class=\"grid\" x1=\"0\" x2=\"400\" "
      "y1=\"200\" y2=\"200\"/><line class=\"grid\" x1=\"200\" x2=\"200\" y1=\"0\" "
      "y2=\"400\"/><g id=\"readings\">";
  char buf[200];
  s += dotPath(
      [k](const std::pair<double, double>& p) {
        return std::pair<double, double>{200 + p.first * k, 200 - p.second * k};
      },
      m.compass, "reading");
  s += "</g><g id=\"ellipses\">";
  for (std::size_t i = 0; i < m.ellipses.size(); ++i) {
    const auto& e = m.ellipses[i];
    std::snprintf(buf, sizeof(buf),
                  "<ellipse class=\"ellipse %s\" cx=\"%.1f\" cy=\"%.1f\" rx=\"%.1f\" ry=\"%.1f\"/>",
                  i == 0 ? "start" : "end", 200 + e.cx * k, 200 - e.cy * k, e.ax * k, e.ay * k);
    s += buf;
  }
  s += "</g><text class=\"axis\" x=\"6\" y=\"14\">mag_y (left) against mag_x (forward), raw "
       "units</text>";
  return s + "</svg>";
}

/// Ticks at the instants a measurement was refused, one row per kind, against time.
std::string statusStrip(const ReportModel& m) {
  // The same time axis as the plots above and below it (TimePlot's margins), each row's label
  // above it, the seconds under the last.
  const double w = 960, t0 = m.first_s, t1 = m.last_s;
  std::string s =
      "<svg class=\"plot\" id=\"status-strip\" viewBox=\"0 0 960 120\" role=\"img\">"
      "<title>refused measurements</title>";
  const std::pair<const char*, const std::vector<double>*> rows[] = {
      {"compass refused", &m.compass_rejected_t},
      {"GPS rejected", &m.gps_rejected_t},
      {"GPS withheld", &m.gps_withheld_t}};
  char buf[160];
  for (std::size_t i = 0; i < 3; ++i) {
    const double y = 14 + 32.0 * static_cast<double>(i);
    std::snprintf(buf, sizeof(buf), "<text class=\"tick\" x=\"%.0f\" y=\"%.0f\">%s (%zu)</text>",
                  timeX(t0, t0, t1, w), y, rows[i].first, rows[i].second->size());
    s += buf;
    std::string d;
    for (double t : *rows[i].second) {
      std::snprintf(buf, sizeof(buf), "M%.1f %.0fv14", timeX(t, t0, t1, w), y + 4);
      d += buf;
    }
    if (!d.empty()) s += "<path class=\"strip-" + std::to_string(i) + "\" d=\"" + d + "\"/>";
  }
  s += timeTicks(t0, t1, w, 114);
  return s + "</svg>";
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

std::string scoresTable(const nlohmann::json& s) {
  if (s.is_null()) return "<p class=\"note\">The drive log has no truth columns: no scores.</p>";
  std::string t =
      "<table id=\"scores-table\"><tr><th>error</th><th>count</th><th>RMS</th>"
      "<th>median</th><th>95th pct</th><th>max</th></tr>";
  char buf[200];
  for (const auto& [key, unit] :
       {std::pair{"heading_error_deg", "deg"}, {"position_error_m", "m"}}) {
    if (!s.contains(key)) continue;
    const auto& e = s[key];
    if (e.is_null()) {
      // a figure over no samples: said, not drawn as a perfect 0
      const std::string why = s.contains("not_scored") && s["not_scored"].contains(key)
                                  ? s["not_scored"][key].get<std::string>()
                                  : "no samples";
      t += std::string("<tr><td>") + key + " (" + unit + ")</td><td colspan=\"5\">not scored (" +
           escape(why) + ")</td></tr>";
      continue;
    }
    std::snprintf(buf, sizeof(buf),
                  "<tr><td>%s (%s)</td><td>%lld</td><td>%.3f</td><td>%.3f</td><td>%.3f</td>"
                  "<td>%.3f</td></tr>",
                  key, unit, e.value("count", 0LL), e.value("rms", 0.0), e.value("median", 0.0),
                  e.value("p95", 0.0), e.value("max", 0.0));
    t += buf;
  }
  t += "</table><table><tr><th>consistency</th><th>within 1 sd</th><th>2 sd</th><th>3 sd</th>"
       "<th>count</th></tr>";
  for (const char* key : {"heading_consistency", "position_consistency"}) {
    if (!s.contains(key)) continue;
    const auto& c = s[key];
    std::snprintf(
        buf, sizeof(buf),
        "<tr><td>%s</td><td>%.1f %%</td><td>%.1f %%</td><td>%.1f %%</td><td>%lld</td></tr>", key,
        100 * c.value("within_1sd", 0.0), 100 * c.value("within_2sd", 0.0),
        100 * c.value("within_3sd", 0.0), c.value("count", 0LL));
    t += buf;
  }
  return t + "</table>";
}

std::string legend() {
  return "<div class=\"legend\"><span><i style=\"background:#1f77b4\"></i>estimate, GPS</span>"
         "<span><i style=\"background:#2ca02c\"></i>estimate, map</span><span><i "
         "style=\"background:#ff7f0e\"></i>estimate, dead reckoning</span><span><i "
         "style=\"background:#111\"></i>truth (dashed)</span><span><i "
         "style=\"background:#9467bd\"></i>GPS fixes (red rings: withheld)</span><span><i "
         "style=\"background:linear-gradient(90deg,#dc0030,#00aa30)\"></i>matched route by "
         "confidence</span><span><i style=\"background:#f3c7c7\"></i>GPS outage</span>"
         "<button id=\"zoom-in\">+</button><button id=\"zoom-out\">&minus;</button><button "
         "id=\"zoom-reset\">reset</button></div>";
}

}  // namespace

void writeReportHtml(std::ostream& o, const ReportModel& m, const ReportOptions& opt) {
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>navigator report: "
    << escape(m.title) << "</title><style>" << kStyle << "</style></head><body>\n";
  o << "<h1>navigator report: " << escape(m.title) << "</h1><p class=\"note\">track "
    << escape(opt.track_path) << ": " << m.track_rows << " rows, " << m.drive_rows
    << " drive-log rows, time_s " << m.first_s << " to " << m.last_s << "</p>\n";
  o << "<h2>Map</h2>" << legend() << mapSvg(m) << "\n";
  TimePlot heading("heading-plot", "heading error with its 3 sd band", "deg", m.first_s, m.last_s);
  std::vector<TimeValue> three_sd;
  for (const TimeValue& p : m.heading_sd) three_sd.push_back({p.t, 3 * p.v});
  auto hr = robustRange({const_cast<std::vector<TimeValue>*>(&m.heading_error), &three_sd});
  const double hmax = std::max(std::abs(hr.first), std::abs(hr.second));
  heading.setRange(-hmax, hmax);
  TimePlot position("position-plot", "position error and its sd", "m", m.first_s, m.last_s);
  auto pr = robustRange({const_cast<std::vector<TimeValue>*>(&m.position_error),
                         const_cast<std::vector<TimeValue>*>(&m.position_sd)});
  position.setRange(0.0, std::max(pr.second, 1.0));
  for (const auto& [a, b] : opt.outages) {
    heading.shade(a, b, "shade");
    position.shade(a, b, "shade");
  }
  heading.band(m.heading_sd, 3.0, "sd");
  heading.line(m.heading_error, "err");
  position.line(m.position_sd, "sdline");
  position.line(m.position_error, "err");
  const char* no_truth = "<p class=\"note\">No truth in the input: nothing to compare.</p>";
  o << "<h2>Heading error</h2>" << (m.heading_error.empty() ? no_truth : heading.svg())
    << "\n<h2>Position error</h2>" << (m.position_error.empty() ? no_truth : position.svg())
    << "\n";
  o << "<h2>Refused measurements</h2>" << statusStrip(m) << "\n";
  o << "<h2>Compass</h2>" << compassSvg(m)
    << "<p class=\"note\">Readings (blue); the estimated ellipse at the start (orange) and, "
       "when the compass was calibrated by then, at the end (green).</p>\n";
  o << "<h2>Calibration</h2>";
  const auto cal = [&](const char* id, const char* title, const char* unit,
                       std::vector<const std::vector<TimeValue>*> series) {
    TimePlot p(id, title, unit, m.first_s, m.last_s, 960, 160);
    std::vector<std::vector<TimeValue>*> rs;
    for (const auto* s : series) rs.push_back(const_cast<std::vector<TimeValue>*>(s));
    const auto r = robustRange(rs);
    p.setRange(r.first, r.second);
    const char* cls[] = {"cal", "cal2"};
    for (std::size_t i = 0; i < series.size(); ++i) p.line(*series[i], cls[i % 2]);
    o << p.svg();
  };
  cal("bias-plot", "gyro bias", "deg/s", {&m.gyro_bias});
  cal("odo-plot", "odometer scale", "true / measured", {&m.odo_scale});
  cal("offset-plot", "compass offsets x (green), y (purple)", "raw", {&m.mag_off_x, &m.mag_off_y});
  cal("axes-plot", "compass semi-axes x (green), y (purple)", "raw", {&m.mag_amp_x, &m.mag_amp_y});
  o << "\n<h2>Scores</h2>" << scoresTable(m.scores);
  if (!m.summary.is_null()) {
    std::string rows;
    flatten(m.summary, "", rows);
    o << "<h2>Run</h2><table id=\"summary-table\">" << rows << "</table>";
  }
  o << "\n<script>" << kScript << "</script></body></html>\n";
}

}  // namespace nav::cli
