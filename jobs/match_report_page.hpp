#pragma once
// navigator match --report: the page for people who evaluate matching. The map with the fixes,
// their snapped points and the matched route by confidence, breaks and off-road fixes marked;
// with --gt-route the missed and extra stretches in two colours and listed with their lengths;
// each fix's distance to its road, its confidence and its candidates against time; the match's
// figures. A section without data is left out, not drawn empty.
#include <nlohmann/json.hpp>
#include <ostream>

#include "report_model.hpp"

namespace nav::cli {

/// The page of `m` (traceReport's) with `summary` (match --json's figures).
void writeMatchReportHtml(std::ostream& out, const ReportModel& m, const nlohmann::json& summary);

}  // namespace nav::cli
