// The match report page (match_report_page.hpp).
#include "match_report_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "report_parts.hpp"
#include "report_svg.hpp"
#include "track_export.hpp"

namespace nav::cli {
namespace {

std::string legend(bool with_truth) {
  std::string s =
      "<div class=\"legend\"><span><i style=\"background:#9467bd\"></i>GPS fixes</span>"
      "<span><i style=\"background:#2ca02c\"></i>snapped points</span><span><i "
      "style=\"background:linear-gradient(90deg,#dc0030,#00aa30)\"></i>matched route by "
      "confidence</span><span><i style=\"background:#d62728\"></i>fixes off the road</span>"
      "<span><i style=\"background:#000\"></i>a new piece (after a break)</span>";
  if (with_truth) {
    s += "<span><i style=\"background:#e377c2\"></i>missed (truth, not matched)</span><span><i "
         "style=\"background:#17becf\"></i>extra (matched, not truth)</span>";
  }
  return s +
         "<button id=\"zoom-in\">+</button><button id=\"zoom-out\">&minus;</button><button "
         "id=\"zoom-reset\">reset</button></div>";
}

/// The stretches of one kind, longest first, with their lengths.
std::string stretchRows(const char* kind, const std::vector<double>& lengths) {
  std::vector<std::size_t> order(lengths.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return lengths[a] > lengths[b]; });
  std::string rows;
  for (std::size_t i : order) {
    rows += std::string("<tr><td>") + kind + " " + std::to_string(i + 1) + "</td><td>" +
            readableNumber(lengths[i]) + " m</td></tr>";
  }
  return rows;
}

/// The ISO time of the first fix, for the plots' titles ("" for a trace without times).
std::string firstTime(const ReportModel& m) {
  return m.first_s > 0.0 ? isoTime(m.first_s, 0.0) : std::string();
}

/// One plot of a per-fix series (all are positive: the axis starts at 0); "" when it has no
/// finite value.
std::string fixPlot(const ReportModel& m, const char* id, const char* title, const char* unit,
                    const std::vector<TimeValue>& series) {
  if (std::none_of(series.begin(), series.end(),
                   [](const TimeValue& p) { return std::isfinite(p.v); })) {
    return {};
  }
  const std::string when = firstTime(m);
  const std::string full =
      when.empty() ? std::string(title) : std::string(title) + ", from " + when;
  TimePlot p(id, full, unit, m.first_s, m.last_s, 960, 200);
  auto r = robustRange({const_cast<std::vector<TimeValue>*>(&series)});
  p.setRange(0.0, std::max(r.second, 1.0));
  p.line(series, "err");
  return p.svg();
}

}  // namespace

void writeMatchReportHtml(std::ostream& o, const ReportModel& m, const nlohmann::json& summary) {
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>navigator match "
       "report: "
    << escape(m.title) << "</title><style>" << reportStyle() << "</style></head><body>\n";
  const std::size_t pieces = m.breaks.size() + (m.snapped.empty() ? 0 : 1);
  o << "<h1>navigator match report: " << escape(m.title) << "</h1><p class=\"note\">"
    << m.drive_rows << " fixes, " << m.snapped.size() << " matched, " << m.offroad_fixes.size()
    << " off the road or far from every road, " << pieces << (pieces == 1 ? " piece" : " pieces")
    << (firstTime(m).empty() ? "" : "; first fix " + firstTime(m)) << "</p>\n";
  const bool with_truth = !m.gt_route.empty();
  o << "<h2>Map</h2>" << legend(with_truth) << mapSvg(m) << "\n";
  if (with_truth) {
    const double missed = std::accumulate(m.missed_m.begin(), m.missed_m.end(), 0.0);
    const double extra = std::accumulate(m.extra_m.begin(), m.extra_m.end(), 0.0);
    o << "<h2>Missed and extra stretches</h2><p class=\"note\">missed " << readableNumber(missed)
      << " m in " << m.missed_m.size() << " stretches, extra " << readableNumber(extra) << " m in "
      << m.extra_m.size() << "</p>";
    if (!m.missed_m.empty() || !m.extra_m.empty()) {
      o << "<table id=\"stretches-table\"><tr><th>stretch</th><th>length</th></tr>"
        << stretchRows("missed", m.missed_m) << stretchRows("extra", m.extra_m) << "</table>";
    }
    o << "\n";
  }
  const std::string distance =
      fixPlot(m, "distance-plot", "each fix's distance to its road", "m", m.fix_distance_m);
  if (!distance.empty()) o << "<h2>Distance to the road</h2>" << distance << "\n";
  const std::string confidence =
      fixPlot(m, "confidence-plot", "the match's confidence", "posterior", m.fix_confidence);
  if (!confidence.empty()) o << "<h2>Confidence</h2>" << confidence << "\n";
  const std::string candidates = fixPlot(m, "candidates-plot", "candidates of each fix",
                                         "roads and the off-road state", m.fix_candidates);
  if (!candidates.empty()) o << "<h2>Candidates</h2>" << candidates << "\n";
  if (summary.is_object()) {
    std::string rows;
    flatten(summary, "", rows);
    o << "<h2>Match</h2><table id=\"summary-table\">" << rows << "</table>";
  }
  o << "\n<script>" << reportScript() << "</script></body></html>\n";
}

}  // namespace nav::cli
