#pragma once
// The pieces the drive report (report_page.hpp) and the match report (match_report_page.hpp)
// draw with: the page's style and pan-and-zoom script, HTML escaping, the map, the summary's
// rows.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "report_model.hpp"

namespace nav::cli {

/// The page's CSS and its script (pan and zoom of the map).
const char* reportStyle();
const char* reportScript();
/// `s` with &, <, >, " escaped for HTML.
std::string escape(const std::string& s);
/// The map: roads, outages, the track (under), the true and matched routes, missed and extra
/// stretches, fixes, snapped points, off-road fixes, breaks, the dashed truth (over).
std::string mapSvg(const ReportModel& m);
/// A number as a reader wants it: 1e4 and more in full, small ones to four digits.
std::string readableNumber(double x);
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

/// Rows "a.b.c | value" of `j` appended to `rows` (arrays of objects a row per member).
void flatten(const nlohmann::json& j, const std::string& prefix, std::string& rows);

}  // namespace nav::cli
