#include "report_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "report_parts.hpp"
#include "report_svg.hpp"

namespace nav::cli {
namespace {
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
    << escape(m.title) << "</title><style>" << reportStyle() << "</style></head><body>\n";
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
  o << "\n<script>" << reportScript() << "</script></body></html>\n";
}

}  // namespace nav::cli
